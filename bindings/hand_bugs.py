"""The bindings' listed bugs, applied one at a time: each must fail a test.

Issue 28 lists plausible one-line bugs in the bindings that their tests
once let pass. Each entry below is one of them, written as an exact
replacement in a source file; this script applies it, rebuilds what it
touches, runs the tests that should catch it, restores the file, and prints
whether a test failed (caught) or not (missed). It is the bindings'
hand-made mutation run, too slow for CI (a Python rebuild is about a
minute); docs/testing.md gives its last result.

    python3 bindings/hand_bugs.py [--only NAME-PREFIX]

Needs what .ci/run installs (the Python package, its build deps, pytest). The Python package
is swapped in place in site-packages and restored after each bug.
"""

from __future__ import annotations

import argparse
import dataclasses
import pathlib
import shutil
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]
C_SRC, PY_SRC, FW_SRC = "bindings/c/src", "bindings/python/src", "bindings/firmware/src"
FMU_SRC = "bindings/fmu/src"


@dataclasses.dataclass
class Bug:
    name: str
    binding: str  # "c", "python", "firmware", "fmu"
    file: str
    old: str
    new: str
    occurrence: int = 1
    tests: str = ""  # pytest paths for python/fmu


PY_CONF = "bindings/python/tests/test_conformance.py"
PY_OUT = "bindings/python/tests/test_outputs.py"
PY_GIL = "bindings/python/tests/test_threads.py"
PY_CONV = "bindings/python/tests/test_conventions.py"
FMU_TESTS = "bindings/fmu"  # FMPy and libcosim, and cargo test -p asv-fixed-time-fmu

BUGS = [
    # -- C (bindings/c/tests/conformance.c replays the corpus)
    Bug("c/surface-eta-nu-swapped", "c", f"{C_SRC}/controller.rs",
        "eta: Vector3::from(eta),\n            nu: Vector3::from(nu),",
        "eta: Vector3::from(nu),\n            nu: Vector3::from(eta),", 2),
    Bug("c/ismc-state-wrong-slice", "c", f"{C_SRC}/controller.rs",
        "a[..3].copy_from_slice", "a[3..6].copy_from_slice"),
    Bug("c/desired-of-model-nu-thrust-swapped", "c", f"{C_SRC}/reference.rs",
        "            Vector3::from(nu),\n            Vector3::from(thrust),",
        "            Vector3::from(thrust),\n            Vector3::from(nu),"),
    Bug("c/ismc-arm-xi-swapped", "c", f"{C_SRC}/controller.rs",
        "AsvController::Ismc(SampledController::new(Ismc::new(vessel, fixed, reaching), h)?)",
        "AsvController::Ismc(SampledController::new(Ismc::new(vessel, fixed, ReachingLaw::new("
        "ReachingGains { xi_1: config.reaching.xi_2, xi_2: config.reaching.xi_1, ..config.reaching })?), h)?)"),
    Bug("c/ftdo-arm-builds-ftuo", "c", f"{C_SRC}/controller.rs",
        "            let observer = Ftdo::with_law(observer_law(config)?)?;\n"
        "            let law = FtdoIsmc::new(Ismc::new(vessel, fixed, reaching), observer);\n"
        "            AsvController::Ftdo(SampledController::new(law, h)?)",
        "            let observer = Ftuo::with_law(InertiaModel::of(&vessel), observer_law(config)?)?;\n"
        "            AsvController::Ftuo(SampledController::new(FtuoIsmc::new(fixed, reaching, observer), h)?)"),
    Bug("c/uniform-observer-ignored", "c", f"{C_SRC}/controller.rs",
        "ASV_OBSERVER_UNIFORM => Ok(ObserverLaw::Uniform(config.uniform_observer))",
        "ASV_OBSERVER_UNIFORM => Ok(ObserverLaw::Paper(config.paper_observer))"),
    Bug("c/anti-windup-inverted", "c", f"{C_SRC}/controller.rs",
        "            0 => false,\n            1 => true,", "            0 => true,\n            1 => false,"),
    Bug("c/rate-limit-infinite", "c", f"{C_SRC}/controller.rs",
        "rate: limits.rate,", "rate: [f64::INFINITY; 3],"),
    Bug("c/reference-t0-ignored", "c", f"{C_SRC}/reference.rs", "            t0,\n", "            t0: 0.0,\n"),
    Bug("c/reference-max-step-ignored", "c", f"{C_SRC}/reference.rs",
        "            max_step,\n", "            max_step: 1e-3,\n"),
    Bug("c/law-vessel-always-cybership2", "c", f"{C_SRC}/controller.rs",
        "let vessel = Vessel::new(*model)?;",
        "let _ = Vessel::new(*model)?; let vessel = Vessel::cybership2();"),
    Bug("c/reference-vessel-always-cybership2", "c", f"{C_SRC}/reference.rs",
        "model: Vessel::new(model)?,", "model: { let _ = model; Vessel::cybership2() },"),
    Bug("c/invalid-kind-never-for-law", "c", f"{C_SRC}/controller.rs",
        "code: ASV_INVALID_KIND,", "code: crate::status::ASV_INVALID_PARAMETER,", 2),
    Bug("c/invalid-kind-never-for-observer", "c", f"{C_SRC}/controller.rs",
        "code: ASV_INVALID_KIND,", "code: crate::status::ASV_INVALID_PARAMETER,", 1),
    Bug("c/last-error-nul-one-past", "c", f"{C_SRC}/status.rs",
        "let n = bytes.len().min(capacity - 1);", "let n = bytes.len().min(capacity);"),
    Bug("c/reset-ignores-t0", "c", f"{C_SRC}/controller.rs",
        "each_law!(c, s => s.reset(t0))?;", "each_law!(c, s => s.reset(0.0 * t0))?;"),
    Bug("c/cybership2-params-off", "c", f"{C_SRC}/reference.rs",
        '*unsafe { write(out, "out")? } = VesselParams::cybership2();',
        '*unsafe { write(out, "out")? } = VesselParams { x_g: 0.0, ..VesselParams::cybership2() };'),
    Bug("c/paper-thrust-off", "c", f"{C_SRC}/reference.rs",
        '*unsafe { write(out, "out")? } = PeriodicThrust::paper();',
        '*unsafe { write(out, "out")? } = PeriodicThrust { yaw: 2.0, ..PeriodicThrust::paper() };'),
    # -- Python: the GIL (test_threads.py)
    Bug("python/gil-reference-advance", "python", f"{PY_SRC}/reference.rs",
        "py.detach(|| inner.advance(dt))", "(|| inner.advance(dt))()", tests=PY_GIL),
    Bug("python/gil-sampled-step", "python", f"{PY_SRC}/sampled.rs",
        "        let tau = py\n            .detach(|| each_law!(inner, c => c.step(dt, &y, &yd)))",
        "        let tau = (|| each_law!(inner, c => c.step(dt, &y, &yd)))()", tests=PY_GIL),
    Bug("python/gil-run-sampled", "python", f"{PY_SRC}/scenario.rs",
        "            .detach(|| scenario.run_sampled(limits, &config))",
        "            .version_info().major.checked_sub(0).map(|_| scenario.run_sampled(limits, &config)).unwrap()",
        tests=PY_GIL),
    Bug("python/gil-run-point", "python", f"{PY_SRC}/study.rs",
        "py.detach(|| run_study_point(study, index))", "(|| run_study_point(study, index))()", tests=PY_GIL),
    Bug("python/gil-run-sweep", "python", f"{PY_SRC}/study.rs",
        "py.detach(|| run_study(inner, &|| {}))", "(|| run_study(inner, &|| {}))()", tests=PY_GIL),
    Bug("python/gil-lemma1-certificate", "python", f"{PY_SRC}/study.rs",
        "        .detach(|| certificate(&law))",
        "        .version_info().major.checked_sub(0).map(|_| certificate(&law)).unwrap()", tests=PY_GIL),
    # -- Python: outputs (test_outputs.py) and the corpus (test_conformance.py)
    Bug("python/trace-s-dot-from-s", "python", f"{PY_SRC}/trace.rs",
        's_dot => s_dot, "ṡ.";', 's_dot => s, "ṡ.";', tests=PY_OUT),
    Bug("python/trace-disturbances-swapped", "python", f"{PY_SRC}/trace.rs",
        '    disturbance => disturbance, "d(t) of (7).";\n'
        '    lumped_disturbance => lumped_disturbance, "Φ of (36).";',
        '    disturbance => lumped_disturbance, "d(t) of (7).";\n'
        '    lumped_disturbance => disturbance, "Φ of (36).";', tests=PY_OUT),
    Bug("python/trace-z-from-estimate", "python", f"{PY_SRC}/trace.rs",
        "rows3(py, self.trace.samples.iter().map(|s| s.controller.z.into()))",
        "rows3(py, self.trace.samples.iter().map(|s| s.controller.estimate.into()))", tests=PY_OUT),
    Bug("python/run-sampled-limits-ignored", "python", f"{PY_SRC}/scenario.rs",
        "let limits = limits.map(|l| l.inner);", "let limits = limits.map(|l| l.inner).filter(|_| false);",
        tests=PY_OUT),
    Bug("python/mass-matrix-inverse-is-mass", "python", f"{PY_SRC}/vessel.rs",
        "array2(py, &self.inner.mass_matrix_inverse())", "array2(py, &self.inner.mass_matrix())", tests=PY_OUT),
    Bug("python/force-jacobian-transposed", "python", f"{PY_SRC}/vessel.rs",
        "map_nu(py, nu, |v| vessel.hydrodynamic_force_jacobian(v))",
        "map_nu(py, nu, |v| vessel.hydrodynamic_force_jacobian(v).transpose())", tests=PY_OUT),
    Bug("python/kinetic-energy-doubled", "python", f"{PY_SRC}/vessel.rs",
        "map_nu(py, nu, |v| vessel.kinetic_energy(v))", "map_nu(py, nu, |v| 2.0 * vessel.kinetic_energy(v))",
        tests=PY_OUT),
    Bug("python/certificate-bound-is-supremum", "python", f"{PY_SRC}/study.rs",
        'd.set_item("bound", c.bound)?;', 'd.set_item("bound", c.grid_supremum)?;', tests=PY_OUT),
    Bug("python/desired-theta-thrust-swapped", "python", f"{PY_SRC}/reference.rs",
        '                vector3("thrust", thrust)?,\n                vector3("theta", theta)?,',
        '                vector3("theta", theta)?,\n                vector3("thrust", thrust)?,', tests=PY_CONF),
    Bug("python/periodic-thrust-overrides-ignored", "python", f"{PY_SRC}/reference.rs",
        "            merged.update(t.as_mapping())?;", "            let _ = t;", tests=PY_CONF),
    Bug("python/reference-thrust-ignored", "python", f"{PY_SRC}/reference.rs",
        "thrust: thrust.map_or_else(PeriodicThrust::paper, |t| t.inner),",
        "thrust: thrust.map_or_else(PeriodicThrust::paper, |_| PeriodicThrust::paper()),", tests=PY_CONF),
    Bug("python/reference-t0-ignored", "python", f"{PY_SRC}/reference.rs",
        "            t0,\n            eta_d", "            t0: 0.0 * t0,\n            eta_d", tests=PY_CONF),
    Bug("python/reset-t0-ignored", "python", f"{PY_SRC}/sampled.rs",
        "each_law!(&mut self.inner, c => c.reset(t0))", "each_law!(&mut self.inner, c => c.reset(0.0 * t0))",
        tests=PY_CONF),
    Bug("python/ismc-model-ignored", "python", f"{PY_SRC}/laws.rs",
        "inner: Ismc::new(model.get().inner, f, r),",
        "inner: Ismc::new(asv_fixed_time::vessel::Vessel::cybership2(), f, r),", tests=PY_CONF),
    Bug("python/uniform-gains-mu-swapped", "python", f"{PY_SRC}/gains.rs",
        "return Ok(ObserverLaw::Uniform(g.get().inner));",
        "return Ok(ObserverLaw::Uniform(asv_fixed_time::control::UniformObserverGains "
        "{ mu_1: g.get().inner.mu_2, mu_2: g.get().inner.mu_1, ..g.get().inner }));", tests=PY_CONF),
    # -- Python: the conventions of issue 28's item 4 (test_conventions.py, test_threads.py)
    Bug("python/bool-arrays-accepted", "python", f"{PY_SRC}/convert.rs",
        "if !matches!(dtype.kind(), b'i' | b'u' | b'f') {", "if !matches!(dtype.kind(), b'b' | b'i' | b'u' | b'f') {",
        tests="bindings/python/tests/test_errors.py"),
    Bug("python/batch-state-first-row-only", "python", f"{PY_SRC}/laws.rs",
        "let xk = <$state>::from_row(&x.row(k));", "let xk = <$state>::from_row(&x.row(0));", tests=PY_CONV),
    Bug("python/gil-nu-maps-batch", "python", f"{PY_SRC}/vessel.rs",
        "let out = py.detach(|| (0..n.unwrap_or(1)).map(|k| f(&v3(&nu, k))).collect());",
        "let out = (0..n.unwrap_or(1)).map(|k| f(&v3(&nu, k))).collect();", tests=PY_GIL),
    Bug("python/gil-plant-rhs-batch", "python", f"{PY_SRC}/vessel.rs",
        '= py.detach(|| {\n            (0..n.unwrap_or(1))\n                .map(|k| {\n                    let (e, v) =\n                        vessel.plant_rhs(&v3(&eta, k), &v3(&nu, k), &v3(&tau, k), &v3(&d, k));\n                    (<[f64; 3]>::from(e), <[f64; 3]>::from(v))\n                })\n                .unzip()\n        });',
        '= (|| {\n            (0..n.unwrap_or(1))\n                .map(|k| {\n                    let (e, v) =\n                        vessel.plant_rhs(&v3(&eta, k), &v3(&nu, k), &v3(&tau, k), &v3(&d, k));\n                    (<[f64; 3]>::from(e), <[f64; 3]>::from(v))\n                })\n                .unzip()\n        })();', tests=PY_GIL),
    Bug("python/pickle-drops-the-held-tau", "python", f"{PY_SRC}/sampled.rs",
        'd.set_item("held", held.to_vec())?;', 'd.set_item("held", vec![0.0; 3])?;', tests=PY_CONV),
    Bug("python/inertia-of-pickles-as-mass", "python", f"{PY_SRC}/laws.rs",
        "            Some(v) => (cls.getattr(\"of\")?, (v.clone(),))",
        "            Some(_) => (cls.clone(), (self.mass(py),))", tests=PY_CONV),
    # -- the firmware (check_f64.py on the host run of the same code)
    Bug("firmware/cos-sin-squared-swapped", "firmware", f"{FW_SRC}/lib.rs",
        "Vector3::new(p.surge as f32, p.sway as f32 * c * c, p.yaw as f32 * s * s)",
        "Vector3::new(p.surge as f32, p.sway as f32 * s * s, p.yaw as f32 * c * c)"),
    Bug("firmware/disturbance-to-the-reference-model", "firmware", f"{FW_SRC}/lib.rs",
        "|s, x| rates(&vessel, x, &desired_thrust(s), &Vector3::zeros()),",
        "|s, x| rates(&vessel, x, &desired_thrust(s), &disturbance(s)),"),
    Bug("firmware/law-stepped-by-half-the-period", "firmware", f"{FW_SRC}/lib.rs",
        "self.controller.step(PERIOD, &y, &yd)", "self.controller.step(PERIOD / 2.0, &y, &yd)"),
    Bug("firmware/max-substep-2e-2", "firmware", f"{FW_SRC}/lib.rs",
        "controller: SampledController::new(law, 1e-3)?,", "controller: SampledController::new(law, 2e-2)?,"),
    Bug("firmware/replay-max-substep-2e-2", "firmware", f"{FW_SRC}/replay.rs",
        "SampledController::new(section_5_3_law()?, 1e-3)?", "SampledController::new(section_5_3_law()?, 2e-2)?"),
    # -- the FMUs (issue 29: build_fmu.py, cargo test -p asv-fixed-time-fmu, pytest bindings/fmu)
    Bug("fmu/law-parameter-ignored", "fmu", f"{FMU_SRC}/instance.rs",
        "law: u32::try_from(self.law)", "law: u32::try_from(2_i32)"),
    Bug("fmu/observer-1-is-the-papers", "fmu", f"{FMU_SRC}/instance.rs",
        "1 => (\n                ASV_OBSERVER_UNIFORM,", "1 => (\n                ASV_OBSERVER_PAPER,"),
    Bug("fmu/law-stepped-by-0.02", "fmu", f"{FMU_SRC}/instance.rs",
        "next.step(h, &y, &desired)", "next.step(0.02, &y, &desired)"),
    Bug("fmu/law-stepped-by-the-period-not-h", "fmu", f"{FMU_SRC}/instance.rs",
        "next.step(h, &y, &desired)", "next.step(self.real(PERIOD), &y, &desired)"),
    Bug("fmu/max-substep-hard-coded", "fmu", f"{FMU_SRC}/instance.rs",
        "max_substep: self.real(MAX_SUBSTEP),", "max_substep: 1e-3,"),
    Bug("fmu/start-time-not-the-reference-models", "fmu", f"{FMU_SRC}/instance.rs",
        "t0: self.time,", "t0: 0.0,"),
    Bug("fmu/nu-d-used-is-eta-d", "fmu", f"{FMU_SRC}/instance.rs",
        "_ if vr < NU_D_USED + 3 => desired.nu()[i - 9],", "_ if vr < NU_D_USED + 3 => desired.eta()[i - 9],"),
    Bug("fmu/communication-point-unchecked", "fmu", f"{FMU_SRC}/slave.rs",
        "if (t - now).abs() > 1e-9 * (1.0 + t.abs()) {", "if false && (t - now).abs() > 1.0 {"),
    Bug("fmu/step-tolerance-2-percent", "fmu", f"{FMU_SRC}/instance.rs",
        "if (h - period).abs() > tolerance {", "if (h - period).abs() > 2e-2 * period {"),
    Bug("fmu/step-tolerance-without-the-ulps-of-t", "fmu", f"{FMU_SRC}/instance.rs",
        "let tolerance = 1e-9 * period + 8.0 * f64::EPSILON * (t.abs() + h.abs());",
        "let tolerance = 1e-9 * period;"),
    Bug("fmu/whole-periods-refused-without-the-reason", "fmu", f"{FMU_SRC}/instance.rs",
        "let why = if whole >= 2.0", "let why = if whole >= 2e9"),
    Bug("fmu/reset-does-nothing", "fmu", f"{FMU_SRC}/fmi2.rs",
        "component.model = Model::new(component.model.kind());", "let _ = Model::new(component.model.kind());"),
    Bug("fmu/set-state-keeps-the-time", "fmu", f"{FMU_SRC}/fmi2.rs",
        "component.model = saved.clone();",
        "let keep = match &component.model { Model::Controller(i) => Some(i.time), _ => None }; "
        "component.model = saved.clone(); "
        "if let (Model::Controller(i), Some(t)) = (&mut component.model, keep) { i.time = t; }"),
    Bug("fmu/get-state-over-an-existing-one-ignored", "fmu", f"{FMU_SRC}/fmi2.rs",
        "*(*out as *mut Model) = now;", "let _ = now;"),
    Bug("fmu/set-integer-keeps-a-stale-tau", "fmu", f"{FMU_SRC}/instance.rs",
        "            TIMING => self.timing = value,\n            _ => return Err(format!(\"no Integer with value reference {vr}\")),\n        }\n        self.pending = None;",
        "            TIMING => self.timing = value,\n            _ => return Err(format!(\"no Integer with value reference {vr}\")),\n        }"),
    Bug("fmu/set-boolean-keeps-a-stale-tau", "fmu", f"{FMU_SRC}/instance.rs",
        "self.own_reference = value;\n        self.pending = None;", "self.own_reference = value;"),
    Bug("fmu/timing-values-swapped", "fmu", f"{FMU_SRC}/instance.rs",
        "0 => Ok(Timing::Immediate),\n            1 => Ok(Timing::OnePeriodDelay),",
        "0 => Ok(Timing::OnePeriodDelay),\n            1 => Ok(Timing::Immediate),"),
    Bug("fmu/controller-built-without-the-timing", "fmu", f"{FMU_SRC}/instance.rs",
        ".with_timing(self.timing()?);", ".with_timing(Timing::Immediate);"),
    Bug("fmu/stale-feedthrough-read-allowed", "fmu", f"{FMU_SRC}/instance.rs",
        "if !delayed && !self.inputs_fresh && after_steps {",
        "if false && !delayed && !self.inputs_fresh && after_steps {"),
    Bug("fmu/setup-in-any-phase", "fmu", f"{FMU_SRC}/slave.rs",
        "        if self != Phase::Instantiated {\n            return Err(format!(\n                \"fmi2SetupExperiment",
        "        if false {\n            return Err(format!(\n                \"fmi2SetupExperiment"),
    Bug("fmu/setup-accepts-nan", "fmu", f"{FMU_SRC}/slave.rs",
        "if !start.is_finite() {", "if start.is_infinite() {"),
    Bug("fmu/outputs-refused-after-terminate", "fmu", f"{FMU_SRC}/instance.rs",
        "                Phase::StepMode | Phase::Terminated => match self.controller.as_ref() {",
        "                Phase::Terminated => return Err(\"terminated\".into()),\n"
        "                Phase::StepMode => match self.controller.as_ref() {"),
    Bug("fmu/logging-on-ignored", "fmu", f"{FMU_SRC}/fmi2.rs",
        "log_events: logging_on != 0,", "log_events: true,"),
    Bug("fmu/unknown-log-category-accepted", "fmu", f"{FMU_SRC}/fmi2.rs",
        "if !LOG_CATEGORIES.iter().any(|(c, _)| *c == name) {", "if false {"),
    Bug("fmu/guid-ignores-the-table", "fmu", f"{FMU_SRC}/variable.rs",
        "    for v in table {", "    for v in &table[..0] {"),
    Bug("fmu/integer-range-not-written", "fmu", f"{FMU_SRC}/model_description.rs",
        '.map(|(lo, hi)| format!(" min=\\"{lo}\\" max=\\"{hi}\\""))', ".map(|_| String::new())"),
    Bug("fmu/exports-the-c-abi", "fmu", "bindings/fmu/Cargo.toml",
        'asv-fixed-time-c = { path = "../c", default-features = false }', 'asv-fixed-time-c = { path = "../c" }'),
    Bug("fmu/vessel-disturbance-ignored", "fmu", f"{FMU_SRC}/vessel.rs",
        "let d = disturbance.value(s);", "let d = disturbance.value(s) * 0.0;"),
    Bug("fmu/vessel-external-input-ignored", "fmu", f"{FMU_SRC}/vessel.rs",
        "} else {\n                    d + external\n                };", "} else {\n                    d\n                };"),
    Bug("fmu/vessel-max-step-hard-coded", "fmu", f"{FMU_SRC}/vessel.rs",
        "(h / self.reals[&MAX_STEP]).ceil()", "(h / 1e-3).ceil()"),
    Bug("fmu/vessel-sub-step-time-frozen", "fmu", f"{FMU_SRC}/vessel.rs",
        "x = rk4_step(f, t + j as f64 * dt, &x, dt);", "x = rk4_step(f, t, &x, dt);"),
    Bug("fmu/vessel-phase-from-the-frequency", "fmu", f"{FMU_SRC}/vessel.rs",
        "self.three(DISTURBANCE + 6),", "self.three(DISTURBANCE + 3),"),
    Bug("fmu/vessel-nu0-from-eta0", "fmu", f"{FMU_SRC}/vessel.rs",
        "(self.three(START), self.three(START + 3))", "(self.three(START), self.three(START))"),
    # The core's Timing, through the Python package's corpus replay and conventions.
    Bug("python/core-delay-state-integrates-the-computed-tau", "python", "crates/asv-fixed-time-core/src/control/sampled.rs",
        "let dx = c.derivative(t, x, y, yd, &tau);", "let dx = c.derivative(t, x, y, yd, &computed);", tests=PY_CONF),
    Bug("python/core-delay-rate-base-is-the-returned-tau", "python", "crates/asv-fixed-time-core/src/control/sampled.rs",
        "Timing::OnePeriodDelay => &self.pending,", "Timing::OnePeriodDelay => &self.held,", tests=PY_CONF),
    Bug("python/core-delay-anti-windup-on-the-computed-flag", "python", "crates/asv-fixed-time-core/src/control/sampled.rs",
        "Timing::OnePeriodDelay => (self.pending, self.pending_limited),",
        "Timing::OnePeriodDelay => (self.pending, computed_limited),", tests=PY_CONF),
    Bug("python/pickle-drops-the-pending-tau", "python", f"{PY_SRC}/sampled.rs",
        'd.set_item("pending", pending.to_vec())?;', 'd.set_item("pending", vec![0.0; 3])?;', tests=PY_CONV),
    Bug("c/timing-values-swapped", "c", f"{C_SRC}/controller.rs",
        "ASV_TIMING_IMMEDIATE => Timing::Immediate,\n            ASV_TIMING_ONE_PERIOD_DELAY => Timing::OnePeriodDelay,",
        "ASV_TIMING_IMMEDIATE => Timing::OnePeriodDelay,\n            ASV_TIMING_ONE_PERIOD_DELAY => Timing::Immediate,"),
    # The Rust reference of the libcosim run (the root crate, through the Python package).
    Bug("python/nanosecond-clock-period-is-t", "python", "src/sim/sampled_loop.rs",
        "SampleClock::Nanoseconds => sample_time(k + 1) - sample_time(k),",
        "SampleClock::Nanoseconds => period,", tests="bindings/fmu/tests/test_libcosim.py"),
    Bug("python/run-sampled-timing-ignored", "python", f"{PY_SRC}/scenario.rs",
        "timing: crate::sampled::timing_of(timing)?,",
        "timing: { crate::sampled::timing_of(timing)?; asv_fixed_time::control::Timing::Immediate },",
        tests="bindings/fmu/tests/test_libcosim.py"),
]


def run(*args, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(args, cwd=REPO, capture_output=True, text=True, **kw)


def apply(bug: Bug) -> str | None:
    """Writes the bug into its file; returns the original text, or None if
    the text to replace is not there (a stale entry)."""
    path = REPO / bug.file
    text = path.read_text()
    at = -1
    for _ in range(bug.occurrence):
        at = text.find(bug.old, at + 1)
        if at < 0:
            return None
    path.write_text(text[:at] + bug.new + text[at + len(bug.old):])
    return text


def c_caught() -> tuple[bool, str]:
    """The corpus replay, plain and under the sanitizers: caught if either fails."""
    if run("cargo", "build", "-q", "-p", "asv-fixed-time-c").returncode:
        return False, "STALE: the bug does not build"
    lib, out = "target/debug/libasv_fixed_time_c.a", REPO / "target" / "c"
    out.mkdir(parents=True, exist_ok=True)
    cases = sorted(str(p) for p in (REPO / "golden" / "conformance").glob("*.txt"))
    verdicts = []
    san = ["-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all"]
    for flags, exe in (([], "bug-conformance"), (san, "bug-conformance-san")):
        run("cc", "-std=c11", *flags, "-I", "bindings/c/include", "bindings/c/tests/conformance.c", lib,
            "-lm", "-lpthread", "-ldl", "-o", str(out / exe), check=True)
        done = run(str(out / exe), *cases, env={"ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1"})
        first = next((l for l in done.stderr.splitlines() if l.strip()), "")
        verdicts.append((done.returncode != 0, first))
    caught = any(c for c, _ in verdicts)
    return caught, next((w for c, w in verdicts if c), "")[:160]


def python_caught(bug: Bug, site: pathlib.Path, original: pathlib.Path) -> tuple[bool, str]:
    build = run("cargo", "build", "-q", "-p", "asv-fixed-time-python", "--features", "pyo3/extension-module")
    if build.returncode:
        return False, "STALE: the bug does not build"
    shutil.copy(REPO / "target" / "debug" / "libasv_fixed_time.so", site)
    try:
        done = run(sys.executable, "-m", "pytest", "-q", "-x", *bug.tests.split())
    finally:
        shutil.copy(original, site)
    # Caught means a test failed, not that pytest could not collect or run.
    failed = [l for l in done.stdout.splitlines() if l.startswith("FAILED")]
    last = (done.stdout.strip().splitlines() or ["no output"])[-1]
    return bool(failed), (failed[0] if failed else last)[:160]


def firmware_caught() -> tuple[bool, str]:
    """The host run of the firmware's code against the Rust f64 results (the
    QEMU run prints the same lines: check.sh diffs the two)."""
    fw = REPO / "bindings" / "firmware"
    done = subprocess.run(["cargo", "run", "--quiet", "--release"], cwd=fw, capture_output=True, text=True)
    if done.returncode:
        return False, "STALE: the bug does not build or run"
    out = REPO / "target" / "hand-bugs-firmware.txt"
    out.write_text(done.stdout)
    check = run(sys.executable, str(fw / "check_f64.py"), str(out))
    return check.returncode != 0, check.stdout.strip().splitlines()[-1][:160]


def fmu_caught() -> tuple[bool, str]:
    """Both FMUs rebuilt, the crate's unit tests, then every FMU test
    (FMPy, libcosim): caught if any fails."""
    build = run(sys.executable, "bindings/fmu/build_fmu.py")
    if build.returncode:
        return False, "STALE: the bug does not build"
    unit = run("cargo", "test", "-q", "-p", "asv-fixed-time-fmu")
    if unit.returncode:
        failed = [l for l in unit.stdout.splitlines() if "FAILED" in l or "panicked" in l]
        return True, (failed[0] if failed else "cargo test -p asv-fixed-time-fmu failed")[:160]
    done = run(sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", FMU_TESTS)
    failed = [l for l in done.stdout.splitlines() if l.startswith("FAILED")]
    last = (done.stdout.strip().splitlines() or ["no output"])[-1]
    return bool(failed), (failed[0] if failed else last)[:160]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="run the bugs whose name starts with this")
    args = parser.parse_args()
    bugs = [b for b in BUGS if b.name.startswith(args.only)]
    site = original = None
    if any(b.binding == "python" for b in bugs):
        # Found without importing it: this process must not map the file
        # it overwrites.
        import importlib.util

        spec = importlib.util.find_spec("asv_fixed_time")
        (package,) = spec.submodule_search_locations
        (site,) = pathlib.Path(package).glob("asv_fixed_time*.so")
        original = REPO / "target" / "hand-bugs-original.so"
        shutil.copy(site, original)
    # The clean tree first: a suite that fails already would mark every bug caught.
    for binding in sorted({b.binding for b in bugs}):
        tests = " ".join(sorted({b.tests for b in bugs if b.binding == binding}))
        probe = Bug("baseline", binding, "", "", "", tests=tests)
        if binding == "c":
            failed, why = c_caught()
        elif binding == "fmu":
            failed, why = fmu_caught()
        elif binding == "firmware":
            failed, why = firmware_caught()
        else:
            failed, why = python_caught(probe, site, original)
        if failed or why.startswith("STALE"):
            raise SystemExit(f"the clean tree fails its {binding} tests: {why}")
        print(f"baseline  {binding}: the clean tree passes", flush=True)
    missed = 0
    for bug in bugs:
        text = apply(bug)
        if text is None:
            missed += 1
            print(f"MISSED  {bug.name}: STALE: the text to replace is not in {bug.file}", flush=True)
            continue
        try:
            if bug.binding == "c":
                caught, why = c_caught()
            elif bug.binding == "fmu":
                caught, why = fmu_caught()
            elif bug.binding == "firmware":
                caught, why = firmware_caught()
            else:
                caught, why = python_caught(bug, site, original)
        finally:
            (REPO / bug.file).write_text(text)
        missed += not caught
        print(f"{'caught' if caught else 'MISSED'}  {bug.name}: {why}", flush=True)
    # Leave the builds of the clean tree behind, not those of the last bug.
    if any(b.binding == "c" for b in bugs):
        c_caught()
    if any(b.binding == "firmware" for b in bugs):
        firmware_caught()
    if any(b.binding == "fmu" for b in bugs):
        fmu_caught()
    print(f"{len(bugs) - missed} of {len(bugs)} caught")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
