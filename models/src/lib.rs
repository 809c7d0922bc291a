//! The paper's models, compiled into Rust by `build.rs` (one module per model,
//! named after the model), and a registry to find them by name.
//!
//! Each module is the output of `wing_compiler::emit::rust` for one
//! `models/*.wing` file (the contract is docs/generated-code.md): sizes,
//! `Params` with the model's defaults, the geometry tables, every matrix of the
//! bilinear model (7) in CSC form and `bilinear_model(&Params)`.
//!
//! ```
//! let model = wing_models::bilinear("triangular").expect("a paper model");
//! assert_eq!(model.n_masses(), wing_models::triangular::N_MASSES);
//! ```

use wing_model::bilinear::{BilinearModel, ModelError};

macro_rules! models {
    ($($name:ident),* $(,)?) => {
        $(
            #[doc = concat!("The `", stringify!($name), "` model, generated from `models/", stringify!($name), ".wing`.")]
            pub mod $name {
                include!(concat!(env!("OUT_DIR"), "/", stringify!($name), ".rs"));
            }
        )*

        /// Names of the compiled-in models, in alphabetical order.
        pub fn names() -> &'static [&'static str] {
            &[$(stringify!($name)),*]
        }

        /// The `.wing` source text of a compiled-in model.
        pub fn source(name: &str) -> Option<&'static str> {
            match name {
                $(stringify!($name) => Some(include_str!(concat!("../", stringify!($name), ".wing"))),)*
                _ => None,
            }
        }

        /// Names of the tunable parameters of a model, in declaration order.
        pub fn tunable_names(name: &str) -> Option<&'static [&'static str]> {
            match name {
                $(stringify!($name) => Some(&$name::Params::NAMES),)*
                _ => None,
            }
        }

        /// Default values of the tunable parameters of a model, in declaration order.
        pub fn default_params(name: &str) -> Option<Vec<f64>> {
            match name {
                $(stringify!($name) => Some($name::Params::default().to_array().to_vec()),)*
                _ => None,
            }
        }

        /// The bilinear model (7) of a compiled-in model at the given tunable values
        /// (declaration order); `None` for an unknown name or a wrong number of values.
        pub fn bilinear_at(name: &str, params: &[f64]) -> Option<Result<BilinearModel, ModelError>> {
            match name {
                $(stringify!($name) => $name::Params::from_slice(params).map(|p| $name::bilinear_model(&p)),)*
                _ => None,
            }
        }
    };
}

models!(high_aspect_pair, high_aspect_single, low_aspect_pair, low_aspect_single, triangular);

/// The bilinear model (7) of a compiled-in model at its default parameters;
/// `None` for an unknown name (or a model whose forward axis is fixed).
pub fn bilinear(name: &str) -> Option<BilinearModel> {
    let params = default_params(name)?;
    bilinear_at(name, &params)?.ok()
}

#[cfg(test)]
mod tests {
    #[test]
    fn registry_knows_every_model_file() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"));
        let mut files: Vec<String> = std::fs::read_dir(dir)
            .expect("models dir")
            .filter_map(|e| e.ok())
            .filter_map(|e| e.file_name().to_str().and_then(|n| n.strip_suffix(".wing")).map(str::to_string))
            .collect();
        files.sort();
        assert_eq!(files, super::names(), "add the new model to the `models!` list in models/src/lib.rs");
    }

    #[test]
    fn every_model_builds_and_has_its_sizes() {
        for name in super::names() {
            let m = super::bilinear(name).unwrap_or_else(|| panic!("{name} builds"));
            assert_eq!(m.parts.name, *name);
            assert_eq!(m.n_theta(), m.parts.j0.dim());
            assert!(super::source(name).is_some_and(|s| s.contains(&format!("model {name}"))));
        }
        assert!(super::bilinear("no_such_model").is_none());
        assert!(super::bilinear_at("triangular", &[]).is_none());
    }
}
