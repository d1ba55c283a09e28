//! `modelDescription.xml` of either FMU, from its variable table: units,
//! causality, variability, start values, Integer ranges, the log
//! categories and the outputs' dependencies. The controller's τ and s
//! depend on every input and its desired state used on the matching
//! desired inputs: true with `timing = 0` (direct feedthrough), a superset
//! with the default one period of delay, where they depend on none (FMI
//! 2.0's dependencies cannot follow a parameter, and a superset only
//! orders a master's calls more strictly than needed). The vessel's η, ν
//! depend on no input (its state).

use std::fmt::Write;

use crate::fmi2::LOG_CATEGORIES;
use crate::slave::Kind;
use crate::variable::Type;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The XML text of `kind`'s model.
pub fn model_description(kind: Kind) -> String {
    let vars = kind.variables();
    let (id, guid) = (kind.identifier(), kind.guid());
    let (what, variable_step) = match kind {
        Kind::Controller => ("Fixed-time trajectory tracking of CyberShip II (Cui and Sun 2020): a sampled ISMC, FTDO-ISMC or FTUO-ISMC controller", false),
        Kind::Vessel => ("CyberShip II (Cui and Sun 2020, eqs. (6)-(7), (10)-(12)) under the disturbance (42): the plant, RK4", true),
    };
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{what}" generationTool="asv-fixed-time-fmu {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="{variable_step}" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    );
    let mut units: Vec<&str> = vars.iter().filter_map(|v| v.unit).collect();
    units.sort();
    units.dedup();
    let _ = writeln!(x, "  <UnitDefinitions>");
    for u in &units {
        let base = match *u {
            "m" => r#"<BaseUnit m="1"/>"#,
            "rad" => r#"<BaseUnit rad="1"/>"#,
            "m/s" => r#"<BaseUnit m="1" s="-1"/>"#,
            "rad/s" => r#"<BaseUnit rad="1" s="-1"/>"#,
            "N" => r#"<BaseUnit kg="1" m="1" s="-2"/>"#,
            "N.m" => r#"<BaseUnit kg="1" m="2" s="-2"/>"#,
            "s" => r#"<BaseUnit s="1"/>"#,
            _ => "<BaseUnit/>",
        };
        let _ = writeln!(x, r#"    <Unit name="{u}">{base}</Unit>"#);
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (name, what) in LOG_CATEGORIES {
        let _ = writeln!(x, r#"    <Category name="{name}" description="{what}"/>"#);
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"50.0\" stepSize=\"0.02\"/>"
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for v in &vars {
        let start = |s: f64| match v.kind {
            Type::Real => format!(" start=\"{s:?}\""),
            Type::Integer => format!(" start=\"{}\"", s as i64),
            Type::Boolean => format!(" start=\"{}\"", if s != 0.0 { "true" } else { "false" }),
        };
        let element = match v.kind {
            Type::Real => {
                let unit = v.unit.map(|u| format!(" unit=\"{u}\"")).unwrap_or_default();
                format!("<Real{unit}{}/>", v.start.map(start).unwrap_or_default())
            }
            Type::Integer => {
                let range = v
                    .range
                    .map(|(lo, hi)| format!(" min=\"{lo}\" max=\"{hi}\""))
                    .unwrap_or_default();
                format!(
                    "<Integer{range}{}/>",
                    v.start.map(start).unwrap_or_default()
                )
            }
            Type::Boolean => format!("<Boolean{}/>", v.start.map(start).unwrap_or_default()),
        };
        let initial = match v.causality {
            "output" => " initial=\"calculated\"",
            _ => "",
        };
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="{}" variability="{}"{initial} description="{}">{element}</ScalarVariable>"#,
            escape(&v.name),
            v.vr,
            v.causality,
            v.variability,
            escape(&v.description)
        );
    }
    let _ = writeln!(x, "  </ModelVariables>");
    // Indices (1-based) into ModelVariables.
    let index = |pred: &dyn Fn(&str) -> bool| -> Vec<usize> {
        vars.iter()
            .enumerate()
            .filter(|(_, v)| pred(v.causality))
            .map(|(i, _)| i + 1)
            .collect()
    };
    let outputs = index(&|c| c == "output");
    let list = |pred: &dyn Fn(&str) -> bool| -> String {
        vars.iter()
            .enumerate()
            .filter(|(_, v)| v.causality == "input" && pred(&v.name))
            .map(|(i, _)| (i + 1).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(x, "  <ModelStructure>");
    let _ = writeln!(x, "    <Outputs>");
    for o in &outputs {
        let name = &vars[o - 1].name;
        let deps = match kind {
            Kind::Vessel => String::new(),
            Kind::Controller if name.starts_with("eta_d_used") => {
                list(&|n| n.starts_with("eta_d["))
            }
            Kind::Controller if name.starts_with("nu_d_used") => list(&|n| n.starts_with("nu_d[")),
            Kind::Controller => list(&|_| true),
        };
        let _ = writeln!(x, r#"      <Unknown index="{o}" dependencies="{deps}"/>"#);
    }
    let _ = writeln!(x, "    </Outputs>");
    // No dependencies attribute: at initialization the outputs depend on
    // the inputs and on the parameters (FMI 2.0: then on all knowns).
    let _ = writeln!(x, "    <InitialUnknowns>");
    for o in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{o}"/>"#);
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}
