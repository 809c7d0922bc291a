pub(crate) fn write(_s: &crate::ir::SymbolicBilinear, _o: &crate::emit::Options) -> String { String::new() }
