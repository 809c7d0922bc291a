//! Feeds arbitrary bytes to the `.wing` front end: it must return a model or
//! diagnostics, never panic, overflow its stack or hang.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    if let Err(d) = wing_dsl::compile_source("fuzz.wing", &src) {
        let _ = d.render(false);
    }
});
