//! Numbers as the service writes them in words: messages, titles, legends and ticks (4
//! significant digits, an exponent far from 1). What a refusal says of a value it quotes
//! exactly is `units::num`.

/// A tick label: short, with an exponent for very small or large magnitudes.
pub fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".to_string();
    }
    if !(1e-3..1e5).contains(&a) {
        let text = format!("{v:.2e}");
        // 1.00e-5 → 1e-5, 2.50e3 → 2.5e3
        return match text.split_once('e') {
            Some((m, e)) => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            None => text,
        };
    }
    let digits = (4 - a.log10().floor() as i32).clamp(0, 8) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// A short number for titles and legends (4 significant digits).
pub fn short(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !a.is_finite() {
        return format!("{v}");
    }
    if !(1e-3..1e6).contains(&a) {
        return tick_label(v);
    }
    let digits = (3 - a.log10().floor() as i32).clamp(0, 8) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The indefinite article of a word: "an angle", "a force".
pub fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(2.5), "2.5");
        assert_eq!(tick_label(100.0), "100");
        assert_eq!(tick_label(0.0012), "0.0012");
        assert_eq!(tick_label(1e-5), "1e-5");
        assert_eq!(tick_label(-2.5e6), "-2.5e6");
        assert_eq!(short(1.591549), "1.592");
        assert_eq!(short(1234.5678), "1235");
    }
}
