//! One operation counter for both generated sources: our Rust functions and CppADCodeGen's C.
//!
//! Counted: binary `+ - * /` and calls of `sin`, `cos` (and the two halves of a `sin_cos`), as an
//! expression engine counts flops; unary minus, assignments, indexing and literals are not operations.
//! A `+` or `-` is binary when the token before it ends an operand (a name, a number, `)` or `]`);
//! the sign of a literal's exponent (`1.5e-3`) is part of the number.

/// Operations in `text`, statement code only (lines starting with `//`, `/*`, `*` or `#` are skipped);
/// an expression continued on the next line (`a\n    + b`) counts as one.
pub fn count_c(text: &str) -> usize {
    let code: Vec<&str> = text
        .lines()
        .map(str::trim_start)
        .filter(|l| {
            !(l.starts_with("//")
                || l.starts_with("/*")
                || l.starts_with('*')
                || l.starts_with('#'))
        })
        .collect();
    count_line(&code.join(" "))
}

/// Operations of the body of `pub fn name<` in a generated module, or `None` when it is not there.
pub fn count_rust_fn(source: &str, name: &str) -> Option<usize> {
    let start = source.find(&format!("\npub fn {name}<"))?;
    let rest = &source[start + 1..];
    let body_start = rest.find('{')?;
    let end = rest.find("\n}\n")?;
    Some(count_c(&rest[body_start..end]))
}

fn count_line(line: &str) -> usize {
    let b = line.as_bytes();
    let mut n = 0;
    let mut i = 0;
    // Whether the last token ended an operand, so that a following + or - is binary.
    let mut operand = false;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_digit()
            || (c == b'.' && !operand && i + 1 < b.len() && b[i + 1].is_ascii_digit())
        {
            // A number: digits, '.', an exponent with its sign, a type suffix.
            i += 1;
            while i < b.len() {
                let d = b[i];
                let exponent_sign = (d == b'+' || d == b'-') && matches!(b[i - 1], b'e' | b'E');
                if d.is_ascii_alphanumeric() || d == b'.' || d == b'_' || exponent_sign {
                    i += 1;
                } else {
                    break;
                }
            }
            operand = true;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            let word = &line[s..i];
            if i < b.len() && b[i] == b'(' {
                n += match word {
                    "sin" | "cos" => 1,
                    "sin_cos" => 2,
                    _ => 0,
                };
            }
            operand = true;
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b'.' {
            // A field or method: `.sin()` and `.cos()` count, `.0` and the rest do not.
            i += 1;
            operand = true;
        } else {
            match c {
                b'+' | b'-' if operand => n += 1,
                b'*' | b'/' => n += 1,
                _ => {}
            }
            operand = matches!(c, b')' | b']');
            i += 1;
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::{count_c, count_rust_fn};

    #[test]
    fn counts_binary_operators_and_trig_but_not_signs_or_exponents() {
        assert_eq!(count_c("v[0] = cos(x[2]) * -1.5e-3 + x[1] / 2.;"), 4);
        assert_eq!(count_c("y[3] = -v[0] - (x[4] * v[1]);"), 2);
        assert_eq!(count_c("// a - b * c\nlet t1 = t0.1 * q[2].sin();"), 2);
        let src = "\npub fn f<T>(q: &V) -> V {\n    let t0 = crate::trig::sin_cos(q[0]);\n    out[0] = t0.0 * t0.1 - q[1];\n}\n";
        assert_eq!(count_rust_fn(src, "f"), Some(4));
        assert_eq!(count_rust_fn(src, "g"), None);
        assert_eq!(count_c("let t2 = t0\n    + t1;"), 1);
    }
}
