//! `report.md` and the self-contained `report.html`, both rendered from one list of blocks
//! so that they say the same thing: [`render`] holds the blocks and their renderings,
//! [`paper`] the paper study's sections, [`deep`] those of `--deep`.

mod deep;
mod paper;
mod render;

use super::Results;
#[cfg(test)]
use super::{FigureRef, RefinementRow};
use crate::error::ReportError;
use crate::output::OutputDir;
use deep::{convergence_blocks, refinement_blocks};
use paper::*;
use render::{to_html, to_markdown, Block};

fn blocks(r: &Results) -> Vec<Block> {
    let mut b = Vec::new();
    intro_blocks(r, &mut b);
    claims_blocks(r, &mut b);
    calibration_blocks(r, &mut b);
    basic_blocks(r, &mut b);
    optimal_blocks(r, &mut b);
    search_blocks(r, &mut b);
    simulation_blocks(r, &mut b);
    convergence_blocks(r, &mut b);
    refinement_blocks(r.refinement.as_deref(), &r.figures, &mut b);
    rerun_blocks(r, &mut b);
    timing_blocks(r, &mut b);
    b
}

/// Writes `report.md` and `report.html` into `dir`.
pub fn write(dir: &mut OutputDir, r: &Results) -> Result<(), ReportError> {
    let blocks = blocks(r);
    dir.write_text("report.md", &to_markdown(&blocks))?;
    let html = to_html(&blocks, dir)?;
    dir.write_text("report.html", &html)?;
    Ok(())
}

/// The refinement section of `rows` as Markdown (the tests' view of it).
#[cfg(test)]
pub(super) fn refinement_markdown(rows: Option<&[RefinementRow]>, figures: &[FigureRef]) -> String {
    let mut b = Vec::new();
    refinement_blocks(rows, figures, &mut b);
    to_markdown(&b)
}

#[cfg(test)]
mod tests {
    use super::render::base64;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (i, o) in
            [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("foobar", "Zm9vYmFy")]
        {
            assert_eq!(base64(i.as_bytes()), o);
        }
    }
}
