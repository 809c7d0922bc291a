//! The front end never panics or overflows its stack: random bytes, random
//! mutations of the paper's models, very deep nesting and huge inputs all give
//! either a model or diagnostics.

use proptest::prelude::*;

const MODELS: [&str; 5] =
    ["triangular", "high_aspect_single", "low_aspect_single", "high_aspect_pair", "low_aspect_pair"];

fn model_text(i: usize) -> String {
    let path = format!("{}/../models/{}.wing", env!("CARGO_MANIFEST_DIR"), MODELS[i % MODELS.len()]);
    std::fs::read_to_string(path).expect("model file")
}

/// Runs the front end; a failure must come with at least one diagnostic that renders.
fn check(src: &str) {
    if let Err(d) = wing_dsl::compile_source("fuzz.wing", src) {
        assert!(!d.items.is_empty());
        assert!(!d.render(false).is_empty());
    }
}

#[derive(Clone, Debug)]
enum Mutation {
    Flip(usize, u8),
    Delete(usize, usize),
    Insert(usize, Vec<u8>),
    Duplicate(usize, usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        (any::<usize>(), 1usize..40).prop_map(|(i, n)| Mutation::Delete(i, n)),
        (
            any::<usize>(),
            proptest::collection::vec(
                prop_oneof![Just(b'('), Just(b')'), Just(b'['), Just(b'#'), Just(b'\n'), any::<u8>()],
                1..20
            )
        )
            .prop_map(|(i, v)| Mutation::Insert(i, v)),
        (any::<usize>(), 1usize..80, any::<usize>()).prop_map(|(i, n, j)| Mutation::Duplicate(i, n, j)),
    ]
}

fn apply(src: &mut Vec<u8>, m: &Mutation) {
    let len = src.len().max(1);
    match m {
        Mutation::Flip(i, b) => {
            if !src.is_empty() {
                let i = i % src.len();
                src[i] ^= b | 1;
            }
        }
        Mutation::Delete(i, n) => {
            let i = i % len;
            let end = (i + n).min(src.len());
            if i < end {
                src.drain(i..end);
            }
        }
        Mutation::Insert(i, v) => {
            let i = i % (src.len() + 1);
            src.splice(i..i, v.iter().copied());
        }
        Mutation::Duplicate(i, n, j) => {
            let i = i % len;
            let end = (i + n).min(src.len());
            let piece: Vec<u8> = src.get(i..end).unwrap_or(&[]).to_vec();
            let j = j % (src.len() + 1);
            src.splice(j..j, piece);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mutated_models_never_panic(which in 0usize..5, muts in proptest::collection::vec(mutation(), 1..6)) {
        let mut src = model_text(which).into_bytes();
        for m in &muts {
            apply(&mut src, m);
        }
        check(&String::from_utf8_lossy(&src));
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let n = 100_000;
    let src = format!("model m\nparam a = {}1{}\n", "(".repeat(n), ")".repeat(n));
    let err = wing_dsl::compile_source("deep.wing", &src).unwrap_err();
    assert!(err.render(false).contains("nested too deeply"));
    let minus = format!("model m\nparam a = {}1\n", "-".repeat(n));
    check(&minus);
    let units = format!("model m\nparam a = 1 [{}]\n", "m*".repeat(n) + "m");
    check(&units);
}

#[test]
fn huge_inputs_are_bounded() {
    // A model followed by megabytes of comment lines is still a model...
    let big_comment = model_text(0) + &"# padding padding padding padding padding\n".repeat(20_000);
    assert!(big_comment.len() < wing_dsl::parse::MAX_SOURCE_BYTES);
    assert!(wing_dsl::compile_source("big.wing", &big_comment).is_ok());
    // ... many parameters chained to each other evaluate without deep recursion ...
    let mut chain = model_text(0);
    for i in 0..20_000 {
        chain.push_str(&format!("param p{} = p{} + 1\n", i + 1, i));
    }
    chain.push_str("param p0 = 1\n");
    let m = wing_dsl::compile_source("chain.wing", &chain).expect("chain compiles");
    assert_eq!(m.params.iter().find(|p| p.name == "p20000").map(|p| p.value), Some(20_001.0));
    // ... and a multi-megabyte file is refused with a diagnostic.
    let huge = "param x = 1 + 1 + 1 + 1\n".repeat(200_000);
    assert!(huge.len() > 4_000_000);
    let err = wing_dsl::compile_source("huge.wing", &huge).unwrap_err();
    assert!(err.render(false).contains("file too large"));
    // A long run of garbage lines stops after a bounded number of errors.
    let garbage = "param = = =\n".repeat(50_000);
    let err = wing_dsl::compile_source("garbage.wing", &garbage).unwrap_err();
    assert!(err.items.len() <= wing_dsl::Diagnostics::MAX_ITEMS + 1);
}

#[test]
fn longest_expressions_evaluate_on_a_test_thread_stack() {
    // Just under the parser's node limit, over a tunable (so the tree is kept) and over numbers.
    let n = wing_dsl::parse::MAX_EXPR_NODES / 2 - 1;
    for term in ["k", "1"] {
        let src = model_text(0) + &format!("param long = 1{}\n", format!(" + {term}").repeat(n));
        check(&src);
        let src = model_text(0) + &format!("param long = 1{}\n", format!(" - -{term} * 2").repeat(n / 3));
        check(&src);
    }
    // Tunable expressions that would grow exponentially by substitution are bounded.
    let mut src = model_text(0) + "param q0 = k\n";
    for i in 1..40 {
        src.push_str(&format!("param q{i} = q{} * q{}\n", i - 1, i - 1));
    }
    let err = wing_dsl::compile_source("blowup.wing", &src).unwrap_err();
    assert!(err.render(false).contains("too large"));
}
