//! One scalar variable of a model description, the helpers that build the
//! two models' tables, and the GUID derived from a table.

/// The type of a variable.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Type {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

/// One scalar variable of the model description.
#[derive(Clone, Debug)]
pub struct Variable {
    /// The name, e.g. `eta[1]` (1-based, as FMI structured names are).
    pub name: String,
    /// The value reference.
    pub vr: u32,
    /// Its type.
    pub kind: Type,
    /// `input`, `output` or `parameter`.
    pub causality: &'static str,
    /// `continuous`, `discrete` or `fixed`.
    pub variability: &'static str,
    /// The unit's name, for Reals.
    pub unit: Option<&'static str>,
    /// The start value (every input and parameter has one).
    pub start: Option<f64>,
    /// The `min` and `max` of an Integer.
    pub range: Option<(i32, i32)>,
    /// What it is.
    pub description: String,
}

/// Three Reals `base[1]`..`base[3]` at value references vr..vr+2.
pub fn vector(
    out: &mut Vec<Variable>,
    base: &str,
    vr: u32,
    io: (&'static str, &'static str),
    units: [&'static str; 3],
    start: Option<[f64; 3]>,
    what: &str,
) {
    for i in 0..3 {
        out.push(Variable {
            name: format!("{base}[{}]", i + 1),
            vr: vr + i as u32,
            kind: Type::Real,
            causality: io.0,
            variability: io.1,
            unit: Some(units[i]),
            start: start.map(|s| s[i]),
            range: None,
            description: format!("{what}, component {}", i + 1),
        });
    }
}

/// A Real parameter (fixed).
pub fn real(name: &str, vr: u32, unit: &'static str, start: f64, what: &str) -> Variable {
    Variable {
        name: name.into(),
        vr,
        kind: Type::Real,
        causality: "parameter",
        variability: "fixed",
        unit: Some(unit),
        start: Some(start),
        range: None,
        description: what.into(),
    }
}

/// An Integer parameter (fixed), with its range.
pub fn integer(name: &str, vr: u32, start: f64, range: (i32, i32), what: &str) -> Variable {
    Variable {
        name: name.into(),
        vr,
        kind: Type::Integer,
        causality: "parameter",
        variability: "fixed",
        unit: None,
        start: Some(start),
        range: Some(range),
        description: what.into(),
    }
}

/// A GUID from `identifier` and every field of every variable: two FNV-1a
/// digests of 64 bits (different offsets) of the table's text, written as
/// 8-4-4-4-12 hex digits. Not a cryptographic hash: it only has to change
/// when the table does, so that an FMU and a master's stale description of
/// it do not match.
pub fn guid_of(identifier: &str, table: &[Variable]) -> String {
    let mut text = String::from(identifier);
    for v in table {
        text.push_str(&format!(
            "|{}:{}:{:?}:{}:{}:{:?}:{:?}:{:?}",
            v.name,
            v.vr,
            v.kind,
            v.causality,
            v.variability,
            v.unit,
            v.start.map(f64::to_bits),
            v.range
        ));
    }
    let fnv = |offset: u64| {
        text.bytes().fold(offset, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        })
    };
    let (a, b) = (fnv(0xcbf2_9ce4_8422_2325), fnv(0x6c62_272e_07bb_0142));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slave::Kind;

    /// Any change to a variable's table entry changes the GUID (a GUID that
    /// ignored the table, or a field of it, fails), and the two models differ.
    #[test]
    fn the_guid_follows_every_field_of_the_table() {
        let table = Kind::Controller.variables();
        let guid = guid_of("AsvFixedTimeController", &table);
        assert_eq!(guid, Kind::Controller.guid());
        assert_ne!(guid, Kind::Vessel.guid());
        assert_eq!(guid.len(), 38);
        let changes: [fn(&mut Variable); 7] = [
            |v| v.name.push('x'),
            |v| v.vr += 1000,
            |v| v.causality = "local",
            |v| v.variability = "tunable",
            |v| v.unit = Some("kg"),
            |v| v.start = v.start.map(|s| s + 1.0).or(Some(1.0)),
            |v| v.range = Some((0, 9)),
        ];
        for (k, change) in changes.iter().enumerate() {
            for at in [0, table.len() / 2, table.len() - 1] {
                let mut t = table.clone();
                change(&mut t[at]);
                assert_ne!(
                    guid_of("AsvFixedTimeController", &t),
                    guid,
                    "change {k} at {at}"
                );
            }
        }
        let mut t = table.clone();
        t.pop();
        assert_ne!(guid_of("AsvFixedTimeController", &t), guid);
        assert_ne!(guid_of("Other", &table), guid);
    }
}
