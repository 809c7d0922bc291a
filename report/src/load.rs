//! Loading a model for a consumer: the text from a path or a compiled-in model's name,
//! declared parameters replaced by given values, the front end and the compiler, then the
//! numeric bilinear model at given tunable values. Shared by the command line, the Python
//! package and sweeps, so they load a model the same way (docs/python.md, docs/sweeps.md).

use std::path::Path;
use wing_compiler::{CompileError, SymbolicBilinear};
use wing_dsl::ast::DeclKind;
use wing_dsl::{Diagnostic, Diagnostics, Model};
use wing_runtime::BilinearModel;

/// Why a model could not be loaded.
#[derive(Debug)]
pub enum LoadError {
    /// Neither a readable file nor a compiled-in model ([`source_message`]).
    Source(String),
    /// The text has errors (parse, check or lattice), with their spans.
    Model(Box<Diagnostics>),
    /// A parameter override or a tunable value is not acceptable (unknown name, not finite).
    Invalid(String),
    /// The symbolic model could not be evaluated at the values.
    Failed(String),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Source(m) | LoadError::Invalid(m) | LoadError::Failed(m) => write!(f, "{m}"),
            LoadError::Model(d) => write!(f, "{}", d.render(false).trim_end()),
        }
    }
}

impl std::error::Error for LoadError {}

/// A checked and compiled model with its source.
pub struct Loaded {
    /// Display name of the source (the path, or `<builtin>/name.wing`).
    pub file_name: String,
    /// The text that was compiled (after parameter overrides; a model adjusted by
    /// [`compile_text_adjusted`] differs from this text by the adjustment).
    pub text: String,
    /// The checked model.
    pub model: Model,
    /// The symbolic bilinear model (tunables still symbols).
    pub symbolic: SymbolicBilinear,
}

/// The names of the models compiled into wingc.
pub fn builtin_names() -> Vec<&'static str> {
    wing_models::names().to_vec()
}

/// Why the text of a model could not be had.
#[derive(Debug)]
pub enum SourceError {
    /// The path exists but cannot be read, or holds no model text (too large, not UTF-8).
    Unreadable(wing_dsl::source_file::ReadError),
    /// Neither a file nor a compiled-in model of that name.
    Unknown,
}

/// The display name and text of `spec`: an existing path, or the name of a compiled-in model.
pub fn read_source(spec: &str) -> Result<(String, String), SourceError> {
    let path = Path::new(spec);
    if path.exists() {
        wing_dsl::read_model_file(path).map(|t| (spec.to_string(), t)).map_err(SourceError::Unreadable)
    } else if let Some(src) = wing_models::source(spec) {
        Ok((format!("<builtin>/{spec}.wing"), src.to_string()))
    } else {
        Err(SourceError::Unknown)
    }
}

/// The message of a [`SourceError`] for `spec`, listing the built-in models when the name
/// is not a path.
pub fn source_message(spec: &str, e: &SourceError) -> String {
    match e {
        SourceError::Unreadable(e) => format!("cannot read `{spec}`: {e}"),
        SourceError::Unknown => {
            let hint = if spec.ends_with(".wing") {
                String::new()
            } else {
                format!("\n  hint: built-in models are: {}", builtin_names().join(", "))
            };
            format!("no such file or built-in model: `{spec}`{hint}")
        }
    }
}

/// Parses, checks and compiles a model's text; every failure as diagnostics.
pub fn compile_text(file_name: String, text: &str) -> Result<Loaded, Diagnostics> {
    compile_text_adjusted(file_name, text, &|_| {})
}

/// As [`compile_text`], with `adjust` applied to the checked model before the compiler
/// derives its equations (the convergence study's continuum scaling rewrites coefficients
/// there; the diagnostics still point into `text`).
pub fn compile_text_adjusted(
    file_name: String,
    text: &str,
    adjust: &dyn Fn(&mut wing_dsl::model::Model),
) -> Result<Loaded, Diagnostics> {
    let mut model = wing_dsl::compile_source(&file_name, text)?;
    adjust(&mut model);
    match wing_compiler::compile(&model) {
        Ok(symbolic) => Ok(Loaded { file_name, text: text.to_string(), model, symbolic }),
        Err(CompileError::Lattice(items)) => Err(Diagnostics::from_items(&file_name, text, items)),
        Err(e) => Err(Diagnostics::from_items(
            &file_name,
            text,
            vec![Diagnostic { message: e.to_string(), labels: vec![], notes: vec![] }],
        )),
    }
}

/// `text` with the defining expression of each named parameter (`param` or `tunable`)
/// replaced by the number, in the parameter's declared unit: `param l_w = 0.14 [m]` with
/// `l_w = 0.2` becomes `param l_w = 0.2 [m]`. Everything computed from the parameter
/// (the planform, the lattice, other parameters) follows. A name the text does not declare
/// is an error listing the declared ones; text that does not parse is returned unchanged
/// (compiling it reports the errors).
pub fn override_params(text: &str, values: &[(String, f64)]) -> Result<String, LoadError> {
    if values.is_empty() {
        return Ok(text.to_string());
    }
    let mut diags = Vec::new();
    let parsed = wing_dsl::parse::parse(text, &mut diags);
    if !diags.is_empty() {
        return Ok(text.to_string());
    }
    let mut declared: Vec<(String, usize, usize)> = Vec::new();
    for decl in &parsed.file.decls {
        if let DeclKind::Param { name, value, .. } = &decl.kind {
            declared.push((name.name.clone(), value.expr.span.start, value.expr.span.end));
        }
    }
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    for (name, v) in values {
        if !v.is_finite() {
            return Err(LoadError::Invalid(format!("parameter `{name}`: {v} is not a finite number")));
        }
        let Some((_, start, end)) = declared.iter().find(|d| &d.0 == name) else {
            let names: Vec<&str> = declared.iter().map(|d| d.0.as_str()).collect();
            return Err(LoadError::Invalid(format!(
                "`{name}` is not a parameter of the model (parameters: {})",
                if names.is_empty() { "none".to_string() } else { names.join(", ") }
            )));
        };
        // `{:?}` prints the shortest text that reads back to the same f64; parentheses keep a
        // negative number one operand
        edits.push((*start, *end, if *v < 0.0 { format!("({v:?})") } else { format!("{v:?}") }));
    }
    edits.sort_by_key(|e| std::cmp::Reverse(e.0));
    let mut out = text.to_string();
    for (start, end, number) in edits {
        out.replace_range(start..end, &number);
    }
    Ok(out)
}

/// Reads `spec`, replaces the parameters of `overrides` (see [`override_params`]), then
/// parses, checks and compiles it.
pub fn load(spec: &str, overrides: &[(String, f64)]) -> Result<Loaded, LoadError> {
    let (file_name, text) = read_source(spec).map_err(|e| match e {
        // a bad byte is a diagnostic with its place, as any other error of the text
        SourceError::Unreadable(e @ wing_dsl::source_file::ReadError::NotUtf8 { .. }) => {
            LoadError::Model(Box::new(Diagnostics::read_error(spec, e)))
        }
        e => LoadError::Source(source_message(spec, &e)),
    })?;
    let text = override_params(&text, overrides)?;
    compile_text(file_name, &text).map_err(|d| LoadError::Model(Box::new(d)))
}

/// A loaded model evaluated at its tunables' defaults with some replaced.
pub struct Prepared {
    /// The source, checked model and symbolic model.
    pub loaded: Loaded,
    /// The numeric bilinear model.
    pub bilinear: BilinearModel,
    /// Every tunable with the value used, in declaration order.
    pub params: Vec<(String, f64)>,
}

/// The error for a name that is not a tunable of `loaded`, listing the tunables.
pub fn not_a_tunable(name: &str, loaded: &Loaded) -> LoadError {
    let names: Vec<&str> = loaded.symbolic.tunables.iter().map(|t| t.name.as_str()).collect();
    LoadError::Invalid(format!(
        "`{name}` is not a tunable parameter of {} (tunables: {})",
        loaded.model.name,
        if names.is_empty() { "none".to_string() } else { names.join(", ") }
    ))
}

/// The error of evaluating a model with the tunables `set`: a value without physical
/// meaning (a tunable set out of its range) is a bad request naming the values set.
pub fn evaluation_error(e: wing_model::bilinear::ModelError, set: &[(String, f64)]) -> LoadError {
    match e {
        wing_model::bilinear::ModelError::Unphysical(why) => {
            let set: Vec<String> = set.iter().map(|(n, v)| format!("{n} = {v}")).collect();
            let with = if set.is_empty() { "the defaults".to_string() } else { set.join(", ") };
            LoadError::Invalid(format!("{why} (with {with})"))
        }
        e => LoadError::Failed(e.to_string()),
    }
}

/// Evaluates `loaded` with the tunable values of `tunables` (the others at their defaults).
pub fn prepare(loaded: Loaded, tunables: &[(String, f64)]) -> Result<Prepared, LoadError> {
    let sym = &loaded.symbolic;
    let mut values = sym.default_params();
    for (name, v) in tunables {
        if !v.is_finite() {
            return Err(LoadError::Invalid(format!("tunable `{name}`: {v} is not a finite number")));
        }
        let i = sym.tunables.iter().position(|t| &t.name == name).ok_or_else(|| not_a_tunable(name, &loaded))?;
        values[i] = *v;
    }
    let bilinear = sym.evaluate(&values).map_err(|e| evaluation_error(e, tunables))?;
    let params = sym.tunables.iter().map(|t| t.name.clone()).zip(values).collect();
    Ok(Prepared { loaded, bilinear, params })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_override_replaces_the_expression_and_keeps_the_unit() {
        let (_, text) = read_source("high_aspect_single").expect("built-in");
        let out = override_params(&text, &[("l_w".into(), 0.2), ("h_b".into(), 0.05)]).expect("override");
        assert!(out.contains("param l_w = 0.2 [m]"), "{out}");
        assert!(out.contains("param h_b = 0.05 [m]"), "{out}");
        let loaded = compile_text("x.wing".into(), &out).expect("compiles");
        let p = |n: &str| loaded.model.params.iter().find(|p| p.name == n).expect("param").value;
        assert_eq!((p("l_w"), p("h_b")), (0.2, 0.05));
    }

    #[test]
    fn an_unknown_parameter_is_named_with_the_declared_ones() {
        let (_, text) = read_source("high_aspect_single").expect("built-in");
        let Err(LoadError::Invalid(m)) = override_params(&text, &[("span".into(), 0.2)]) else { panic!() };
        assert!(m.contains("`span`") && m.contains("l_w"), "{m}");
        let Err(LoadError::Invalid(m)) = override_params(&text, &[("l_w".into(), f64::NAN)]) else { panic!() };
        assert!(m.contains("finite"), "{m}");
    }
}
