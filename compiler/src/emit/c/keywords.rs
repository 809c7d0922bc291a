//! C reserved words and names the generated header relies on, or that the standard headers
//! it includes (and `<complex.h>`) define as macros.

/// C99 keywords plus identifiers from `<math.h>` / `<string.h>` a field name could shadow in a macro context.
pub const RESERVED: &[&str] = &[
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "_Bool",
    "_Complex",
    "_Imaginary",
    "bool",
    "true",
    "false",
    "NAN",
    "INFINITY",
    "errno",
    "assert",
    // object-like macros of the headers the generated code includes (<math.h>, <stddef.h>,
    // <stdio.h>, <stdint.h>, <float.h>, <string.h>) and of <complex.h>, which a
    // controller may include beside it (`I`, a natural name for an inertia)
    "NULL",
    "EOF",
    "BUFSIZ",
    "FILENAME_MAX",
    "FOPEN_MAX",
    "SEEK_SET",
    "SEEK_CUR",
    "SEEK_END",
    "stdin",
    "stdout",
    "stderr",
    "offsetof",
    "I",
    "complex",
    "imaginary",
    "math_errhandling",
    "MATH_ERRNO",
    "MATH_ERREXCEPT",
    "DECIMAL_DIG",
    "FLT_EVAL_METHOD",
    "FLT_ROUNDS",
    "FLT_RADIX",
    // C23 keywords, which a newer compiler's default mode has
    "alignas",
    "alignof",
    "constexpr",
    "nullptr",
    "static_assert",
    "thread_local",
    "typeof",
    "typeof_unqual",
];

/// Prefixes of the macro families of those headers (`FP_NAN`, `M_PI`, `HUGE_VAL`,
/// `INT32_MAX`, `DBL_EPSILON`, ...): a name with one is escaped as a reserved word is.
const RESERVED_PREFIXES: &[&str] = &[
    "FP_",
    "M_",
    "HUGE_VAL",
    "INT",
    "UINT",
    "SIZE_",
    "PTRDIFF_",
    "SIG_ATOMIC_",
    "WCHAR_",
    "WINT_",
    "FLT_",
    "DBL_",
    "LDBL_",
];

/// Whether `name` is a C reserved word or one of the names above.
fn reserved(name: &str) -> bool {
    // the prefixed families are all upper case after the prefix (`INT32_MAX`, not `Integral`)
    let family = |p: &&str| {
        name.strip_prefix(*p).is_some_and(|rest| !rest.is_empty() && !rest.bytes().any(|b| b.is_ascii_lowercase()))
    };
    RESERVED.contains(&name) || name == "HUGE_VAL" || RESERVED_PREFIXES.iter().any(family)
}

/// The identifier to emit for a name from the model (a reserved word gets a trailing underscore).
pub fn escape(name: &str) -> String {
    if reserved(name) {
        format!("{name}_")
    } else {
        name.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn keywords_and_standard_macros_are_escaped_and_other_names_are_not() {
        for name in ["int", "NULL", "EOF", "I", "M_PI", "FP_ZERO", "HUGE_VAL", "HUGE_VALF", "INT32_MAX", "DBL_EPSILON"]
        {
            assert_eq!(escape(name), format!("{name}_"), "{name}");
        }
        for name in ["k", "i", "Integral", "M", "INT", "FP_", "m_pi", "INTERNAL_x", "l_w"] {
            assert_eq!(escape(name), name, "{name}");
        }
    }
}
