//! Number fields that say what happened to a value: refused text and values out of range get a
//! message right under the field instead of being silently reverted or cut.
//!
//! [`slider_field`] and [`drag_field`] wrap egui's `Slider` and `DragValue` (which keep their
//! labels as accessibility names). Typed text goes through [`checked_parser`]: a number within the
//! field's valid range is taken; one outside it is set to the nearest end and the field says so;
//! text that is not a number (`abc`, `2,5`, `inf`) leaves the value as it was and the field says
//! why. A value set any other way (a slider drag, a screen reader) is clamped into the valid range
//! the same way, with the same message. The messages live in [`Notes`], keyed by the field's
//! label, and go when the field next takes a value.

use std::cell::Cell;
use std::collections::BTreeMap;
use std::ops::RangeInclusive;

use egui::{Response, RichText, Ui};

use crate::numbers::{fixed, without_negative_zero};

use super::style::BAD;

/// Messages at fields, by field label.
pub type Notes = BTreeMap<String, String>;

/// What the parser made of the last typed text: `Ok` taken as it was, `Err` what was wrong.
pub type Parsed = Cell<Option<Result<(), FieldNote>>>;

/// What was wrong with a value for a field, and what the field did about it (the message shown
/// under the field).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldNote {
    /// A number outside the field's range: set to the nearest end.
    #[error("{name}: {} is outside {}; set to {}", fmt_value(*value), range_text(range, unit), fmt_value(*set_to))]
    OutOfRange {
        /// The field.
        name: String,
        /// The value given.
        value: f64,
        /// The value set.
        set_to: f64,
        /// The field's range.
        range: RangeInclusive<f64>,
        /// Its unit (may be empty).
        unit: String,
    },
    /// Typed text that reads as an infinite number or NaN: the value was kept.
    #[error("{name}: '{text}' is not a finite number; the value was kept")]
    TypedNotFinite {
        /// The field.
        name: String,
        /// What was typed.
        text: String,
    },
    /// Typed text with a decimal comma: the value was kept.
    #[error("{name}: '{text}' is not a number here: write the decimals after a point ({with_point}); the value was kept")]
    DecimalComma {
        /// The field.
        name: String,
        /// What was typed.
        text: String,
        /// The same with a point.
        with_point: String,
    },
    /// Typed text that is no number: the value was kept.
    #[error("{name}: '{text}' is not a number; the value was kept")]
    NotANumber {
        /// The field.
        name: String,
        /// What was typed.
        text: String,
    },
    /// A value that was not finite (set from elsewhere): set to a valid one.
    #[error("{name}: not a finite number; set to {}", fmt_value(*set_to))]
    NotFinite {
        /// The field.
        name: String,
        /// The value set.
        set_to: f64,
    },
}

/// A number written for a message: up to 4 decimals, no trailing zeros, never "-0".
pub fn fmt_value(v: f64) -> String {
    let s = fixed(v, 4);
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// What a slider or drag value shows: egui's own text with `decimals`, never "-0.00".
pub fn shown_value(v: f64, decimals: RangeInclusive<usize>) -> String {
    without_negative_zero(egui::emath::format_with_decimals_in_range(v, decimals))
}

fn range_text(range: &RangeInclusive<f64>, unit: &str) -> String {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    match (range.start().is_finite(), range.end().is_finite()) {
        (true, true) => format!(
            "{} … {}{unit}",
            fmt_value(*range.start()),
            fmt_value(*range.end())
        ),
        (true, false) => format!("≥ {}{unit}", fmt_value(*range.start())),
        (false, true) => format!("≤ {}{unit}", fmt_value(*range.end())),
        (false, false) => "any number".into(),
    }
}

/// The note for `value` outside `range`, set to `clamped`.
pub fn out_of_range(
    name: &str,
    value: f64,
    clamped: f64,
    range: &RangeInclusive<f64>,
    unit: &str,
) -> FieldNote {
    FieldNote::OutOfRange {
        name: name.to_owned(),
        value,
        set_to: clamped,
        range: range.clone(),
        unit: unit.to_owned(),
    }
}

/// Parses typed text for the field `name`: whitespace ignored, `−` read as a minus. Writes what
/// happened into `out`; returns the value to set (clamped into `range`) or `None` to keep the old.
pub fn checked_parser<'a>(
    name: &'a str,
    unit: &'a str,
    range: RangeInclusive<f64>,
    out: &'a Parsed,
) -> impl Fn(&str) -> Option<f64> + 'a {
    move |text: &str| {
        let clean: String = text
            .chars()
            .filter(|c| !c.is_whitespace())
            .map(|c| if c == '−' { '-' } else { c })
            .collect();
        match clean.parse::<f64>() {
            Ok(v) if v.is_finite() => {
                let c = v.clamp(*range.start(), *range.end());
                out.set(Some(if c == v {
                    Ok(())
                } else {
                    Err(out_of_range(name, v, c, &range, unit))
                }));
                Some(c)
            }
            Ok(_) => {
                out.set(Some(Err(FieldNote::TypedNotFinite {
                    name: name.to_owned(),
                    text: text.trim().to_owned(),
                })));
                None
            }
            Err(_) if clean.replace(',', ".").parse::<f64>().is_ok() => {
                out.set(Some(Err(FieldNote::DecimalComma {
                    name: name.to_owned(),
                    text: text.trim().to_owned(),
                    with_point: clean.replace(',', "."),
                })));
                None
            }
            Err(_) => {
                out.set(Some(Err(FieldNote::NotANumber {
                    name: name.to_owned(),
                    text: text.trim().to_owned(),
                })));
                None
            }
        }
    }
}

/// After a field: clamps `value` into `valid` (with a message when it had to), then records what
/// the parser said, or clears the field's message when the field took a value. Returns true when
/// the messages changed.
fn settle(
    notes: &mut Notes,
    name: &str,
    unit: &str,
    value: &mut f64,
    valid: &RangeInclusive<f64>,
    parsed: &Parsed,
    changed: bool,
) -> bool {
    let before = notes.get(name).cloned();
    let mut result = parsed.take();
    if value.is_finite() {
        let c = value.clamp(*valid.start(), *valid.end());
        if c != *value {
            result = Some(Err(out_of_range(name, *value, c, valid, unit)));
            *value = c;
        }
    } else {
        *value = value.clamp(*valid.start(), *valid.end());
        if !value.is_finite() {
            *value = valid.start().max(0.0).min(*valid.end());
        }
        result = Some(Err(FieldNote::NotFinite {
            name: name.to_owned(),
            set_to: *value,
        }));
    }
    match result {
        Some(Err(e)) => {
            notes.insert(name.to_owned(), e.to_string());
        }
        Some(Ok(())) => {
            notes.remove(name);
        }
        None if changed => {
            notes.remove(name);
        }
        None => {}
    }
    notes.get(name) != before.as_ref()
}

/// The message at the field `name`, if any.
pub fn note_ui(ui: &mut Ui, notes: &Notes, name: &str) {
    if let Some(n) = notes.get(name) {
        ui.label(RichText::new(n).small().color(BAD));
    }
}

/// A number field: its label (also its accessibility name), unit and valid range.
#[derive(Debug, Clone, PartialEq)]
pub struct Field<'a> {
    /// The label.
    pub name: &'a str,
    /// The unit for messages (`m`, `kg`, `N`; may be empty).
    pub unit: &'a str,
    /// The values it takes.
    pub valid: RangeInclusive<f64>,
}

impl<'a> Field<'a> {
    /// The field `name` in `unit` taking values in `valid`.
    pub fn new(name: &'a str, unit: &'a str, valid: RangeInclusive<f64>) -> Self {
        Self { name, unit, valid }
    }
}

/// A slider over `shown` for `field` (any typed value in its valid range), with its message
/// under it.
pub fn slider_field(
    ui: &mut Ui,
    notes: &mut Notes,
    value: &mut f64,
    field: &Field<'_>,
    shown: RangeInclusive<f64>,
    decimals: usize,
) -> Response {
    let Field { name, unit, valid } = field;
    let parsed = Parsed::new(None);
    let r = ui.add(
        egui::Slider::new(value, shown)
            .text(*name)
            .max_decimals(decimals)
            .clamping(egui::SliderClamping::Never)
            .custom_formatter(shown_value)
            .custom_parser(checked_parser(name, unit, valid.clone(), &parsed)),
    );
    if settle(notes, name, unit, value, valid, &parsed, r.changed()) {
        ui.ctx().request_repaint();
    }
    note_ui(ui, notes, name);
    r
}

/// A drag value for `field` (its name for screen readers, `prefix` on screen); its message is
/// drawn by the caller ([`note_ui`]), under the row the value sits in.
pub fn drag_field(
    ui: &mut Ui,
    notes: &mut Notes,
    value: &mut f64,
    field: &Field<'_>,
    prefix: &str,
    speed: f64,
) -> Response {
    let Field { name, unit, valid } = field;
    let parsed = Parsed::new(None);
    let r = ui.add(
        egui::DragValue::new(value)
            .speed(speed)
            .max_decimals(3)
            .prefix(prefix)
            .range(valid.clone())
            .custom_formatter(shown_value)
            .custom_parser(checked_parser(name, unit, valid.clone(), &parsed)),
    );
    let shown = *value;
    r.widget_info(|| egui::WidgetInfo {
        label: Some((*name).to_owned()),
        ..egui::WidgetInfo::drag_value(true, shown)
    });
    if settle(notes, name, unit, value, valid, &parsed, r.changed()) {
        ui.ctx().request_repaint();
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (Option<f64>, Option<Result<(), FieldNote>>) {
        let out = Parsed::new(None);
        let v = checked_parser("x (m)", "m", -8.75..=8.75, &out)(text);
        (v, out.take())
    }

    #[test]
    fn typed_text_is_taken_clamped_or_refused_with_a_reason() {
        assert_eq!(parse(" 2.5 "), (Some(2.5), Some(Ok(()))));
        assert_eq!(parse("−1"), (Some(-1.0), Some(Ok(()))));
        let (v, note) = parse("10");
        assert_eq!(v, Some(8.75));
        let note = note.expect("a note").expect_err("out of range").to_string();
        assert!(
            note.contains("10 is outside -8.75 … 8.75 m; set to 8.75"),
            "{note}"
        );
        for (text, says) in [
            ("abc", "'abc' is not a number"),
            ("2,5", "write the decimals after a point (2.5)"),
            ("inf", "not a finite number"),
            ("", "'' is not a number"),
        ] {
            let (v, note) = parse(text);
            assert_eq!(v, None, "{text}");
            let note = note.expect("a note").expect_err(text).to_string();
            assert!(note.contains(says), "{text}: {note}");
        }
    }

    #[test]
    fn values_are_written_tidily() {
        assert_eq!(fmt_value(8.75), "8.75");
        assert_eq!(fmt_value(10.0), "10");
        assert_eq!(fmt_value(-0.00001), "0");
        assert_eq!(fmt_value(1e6), "1000000");
        // What a slider shows for a value a drag left a hair below zero.
        assert_eq!(shown_value(-1e-12, 2..=2), "0.00");
        assert_eq!(shown_value(-0.3, 2..=2), "-0.30");
    }
}
