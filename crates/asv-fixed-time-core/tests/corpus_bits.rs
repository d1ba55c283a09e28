//! The conformance corpus (`golden/conformance`, written by the root crate's
//! `examples/conformance_corpus`) replayed by the core alone, bit for bit:
//! the reference model (13)–(14) with Θ_d of (19), s of (22), τ of (24),
//! (31), (39) through the sampled controller, its state and clock, and the
//! plant (6)–(7) under the disturbance (42) from one sample to the next.
//!
//! Run twice by CI, in two builds: inside `cargo test` (the workspace's
//! features unified, so nalgebra has `std`) and as `cargo test -p
//! asv-fixed-time-core --test corpus_bits` (nalgebra without `std`, the
//! build of a crate that depends on the core alone, the firmware's). Both
//! must equal the corpus the std build wrote: where the transcendental
//! functions come from must not depend on the features a build unifies
//! (`scalar::math`).

use std::collections::BTreeMap;
use std::path::PathBuf;

use asv_fixed_time_core::control::{
    sliding_surface, ActuatorLimits, Controller, FixedTimeGains, FixedTimeLaw, Ftdo, FtdoIsmc,
    Ftuo, FtuoIsmc, InertiaModel, IntegrableState, Ismc, Measurement, ObserverGains, ObserverLaw,
    ReachingGains, ReachingLaw, SampledController, Timing, TrackingErrors, UniformObserverGains,
};
use asv_fixed_time_core::disturbance::{Disturbance, SinusoidalDisturbance};
use asv_fixed_time_core::ode::rk4_step;
use asv_fixed_time_core::reference::{Desired, PeriodicThrust, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time_core::vessel::{Vessel, VesselParams};
use nalgebra::{SVector, Vector3};

/// One case: its header by keyword, and its events in order.
struct Case {
    name: String,
    header: BTreeMap<String, Vec<f64>>,
    events: Vec<Event>,
}

enum Event {
    Reset(f64),
    Sample(Vec<f64>),
}

fn parse(name: &str, text: &str) -> Case {
    let mut header = BTreeMap::new();
    let mut events = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let mut words = line.split(' ');
        let key = words.next().unwrap();
        if key == "case" {
            continue;
        }
        let numbers: Vec<f64> = words
            .map(|w| w.parse().unwrap_or_else(|e| panic!("{name}: `{w}`: {e}")))
            .collect();
        match key {
            "reset" => events.push(Event::Reset(numbers[0])),
            "sample" => {
                assert_eq!(numbers.len(), 36, "{name}: a sample has 36 numbers");
                events.push(Event::Sample(numbers));
            }
            _ => {
                header.insert(key.to_string(), numbers);
            }
        }
    }
    Case {
        name: name.into(),
        header,
        events,
    }
}

impl Case {
    fn get(&self, key: &str) -> &[f64] {
        self.header
            .get(key)
            .unwrap_or_else(|| panic!("{}: no `{key}`", self.name))
    }
    fn one(&self, key: &str) -> f64 {
        self.get(key)[0]
    }
    fn vessel(&self, key: &str) -> Vessel {
        let numbers = self.get(key);
        // Every field from the file: a short line must not leave CyberShip
        // II's values in place unnoticed.
        assert_eq!(numbers.len(), 23, "{}: `{key}` has 23 numbers", self.name);
        let mut params = VesselParams::cybership2();
        for ((_, slot), x) in params.fields_mut().into_iter().zip(numbers) {
            *slot = *x;
        }
        Vessel::new(params).unwrap()
    }
}

fn a3(x: &[f64]) -> [f64; 3] {
    [x[0], x[1], x[2]]
}

fn v3(x: &[f64]) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

/// The sampled controller of one case's law.
enum Sampled {
    Ismc(SampledController<Ismc>),
    Ftdo(SampledController<FtdoIsmc>),
    Ftuo(SampledController<FtuoIsmc>),
}

fn configured<C: Controller>(case: &Case, law: C) -> SampledController<C>
where
    C::State: IntegrableState<f64>,
{
    let timing = if case.one("timing") == 1.0 {
        Timing::OnePeriodDelay
    } else {
        Timing::Immediate
    };
    let c = SampledController::new(law, case.one("max_substep"))
        .unwrap()
        .with_timing(timing);
    if case.one("limits") == 1.0 {
        c.with_limits(ActuatorLimits {
            magnitude: a3(case.get("magnitude")),
            rate: a3(case.get("rate")),
            anti_windup: case.one("anti_windup") == 1.0,
        })
        .unwrap()
    } else {
        c
    }
}

impl Sampled {
    fn of(case: &Case) -> Self {
        let f = case.get("fixed_time");
        let fixed = FixedTimeLaw::new(FixedTimeGains {
            rho: f[0],
            k1: f[1],
            k1_prime: f[2],
            k1_double_prime: f[3],
            k2: f[4],
            k2_prime: f[5],
            k2_double_prime: f[6],
        })
        .unwrap();
        let r = case.get("reaching");
        let reaching = ReachingLaw::new(ReachingGains {
            xi_1: r[0],
            xi_2: r[1],
            alpha: r[2],
            beta: r[3],
        })
        .unwrap();
        let (p, u) = (case.get("paper_observer"), case.get("uniform_observer"));
        let observer = if case.one("observer") == 0.0 {
            ObserverLaw::Paper(ObserverGains {
                lambda_1: a3(&p[0..]),
                lambda_2: a3(&p[3..]),
                beta: a3(&p[6..]),
                gamma: a3(&p[9..]),
            })
        } else {
            ObserverLaw::Uniform(UniformObserverGains {
                k_1: a3(&u[0..]),
                k_2: a3(&u[3..]),
                mu_1: a3(&u[6..]),
                mu_2: a3(&u[9..]),
            })
        };
        let model = case.vessel("model");
        match case.one("law") as u32 {
            0 => Sampled::Ismc(configured(case, Ismc::new(model, fixed, reaching))),
            1 => {
                let ftdo = Ftdo::with_law(observer).unwrap();
                let law = FtdoIsmc::new(Ismc::new(model, fixed, reaching), ftdo);
                Sampled::Ftdo(configured(case, law))
            }
            _ => {
                let ftuo = Ftuo::with_law(InertiaModel::of(&model), observer).unwrap();
                Sampled::Ftuo(configured(case, FtuoIsmc::new(fixed, reaching, ftuo)))
            }
        }
    }

    fn reset(&mut self, t0: f64) {
        match self {
            Sampled::Ismc(c) => c.reset(t0),
            Sampled::Ftdo(c) => c.reset(t0),
            Sampled::Ftuo(c) => c.reset(t0),
        }
        .unwrap()
    }

    fn step(&mut self, dt: f64, y: &Measurement, yd: &Desired) -> Vector3<f64> {
        match self {
            Sampled::Ismc(c) => c.step(dt, y, yd),
            Sampled::Ftdo(c) => c.step(dt, y, yd),
            Sampled::Ftuo(c) => c.step(dt, y, yd),
        }
        .unwrap()
    }

    /// The state as the corpus writes it (the ISMC's z and six zeros).
    fn state(&self) -> Option<[f64; 9]> {
        match self {
            Sampled::Ismc(c) => c
                .state()
                .map(|z| [z[0], z[1], z[2], 0., 0., 0., 0., 0., 0.]),
            Sampled::Ftdo(c) => c.state().map(|x| x.to_array()),
            Sampled::Ftuo(c) => c.state().map(|x| x.to_array()),
        }
    }

    fn was_limited(&self) -> bool {
        match self {
            Sampled::Ismc(c) => c.was_limited(),
            Sampled::Ftdo(c) => c.was_limited(),
            Sampled::Ftuo(c) => c.was_limited(),
        }
    }

    fn time(&self) -> f64 {
        match self {
            Sampled::Ismc(c) => c.time(),
            Sampled::Ftdo(c) => c.time(),
            Sampled::Ftuo(c) => c.time(),
        }
    }
}

/// The bits of each number, so that -0.0 and 0.0 differ as the corpus
/// writes them.
fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Replays `case`; returns the number of samples, panicking at the first
/// number that differs in any bit, with the case, the sample and the field.
fn replay(case: &Case) -> usize {
    let mut controller = Sampled::of(case);
    controller.reset(case.one("start"));
    let r = case.get("reference");
    let t = case.get("reference_thrust");
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: case.vessel("reference_model"),
        thrust: PeriodicThrust {
            surge: t[0],
            sway: t[1],
            yaw: t[2],
            angular_frequency: t[3],
        },
        t0: r[0],
        eta_d: v3(&r[1..]),
        nu_d: v3(&r[4..]),
        max_step: r[7],
    })
    .unwrap();
    let period = case.one("period");
    let plant = Vessel::cybership2();
    let disturbance = SinusoidalDisturbance::paper();
    let mut plant_t = r[0];
    let mut next_plant: Option<SVector<f64, 6>> = None;
    let mut samples = 0;
    for event in &case.events {
        let x = match event {
            Event::Reset(t0) => {
                controller.reset(*t0);
                continue;
            }
            Event::Sample(x) => x,
        };
        let at = |what: &str| format!("{}: sample {samples}: {what}", case.name);
        if let Some(p) = next_plant {
            assert_eq!(bits(p.as_slice()), bits(&x[1..7]), "{}", at("plant η, ν"));
        }
        let y = Measurement {
            eta: v3(&x[1..]),
            nu: v3(&x[4..]),
        };
        let yd = reference.desired();
        let desired = [yd.eta(), yd.nu(), yd.thrust(), yd.theta()];
        let desired: Vec<f64> = desired.iter().flat_map(|v| v.iter().copied()).collect();
        assert_eq!(
            bits(&desired),
            bits(&x[7..19]),
            "{}",
            at("η_d, ν_d, τ_d, Θ_d")
        );
        let z = controller.state().map_or([0.0; 3], |s| a3(&s));
        let s = sliding_surface(&TrackingErrors::new(&y, &yd).sigma_e, &Vector3::from(z));
        assert_eq!(bits(s.as_slice()), bits(&x[19..22]), "{}", at("s"));
        let tau = controller.step(x[0], &y, &yd);
        assert_eq!(bits(tau.as_slice()), bits(&x[22..25]), "{}", at("τ"));
        let limited = f64::from(u8::from(controller.was_limited()));
        assert_eq!(limited, x[25], "{}", at("limited"));
        let state = controller.state().unwrap_or([f64::NAN; 9]);
        assert_eq!(bits(&state), bits(&x[26..35]), "{}", at("x_c"));
        assert_eq!(
            controller.time().to_bits(),
            x[35].to_bits(),
            "{}",
            at("clock")
        );
        // The plant over the period with τ held, RK4 at ≤ 1 ms, as the
        // generator ran it.
        let n = (period / 1e-3).ceil();
        let h = period / n;
        let mut p = SVector::<f64, 6>::from_column_slice(&x[1..7]);
        for j in 0..n as usize {
            p = rk4_step(
                |s, p: &SVector<f64, 6>| {
                    let (eta_dot, nu_dot) = plant.plant_rhs(
                        &p.fixed_rows::<3>(0).into_owned(),
                        &p.fixed_rows::<3>(3).into_owned(),
                        &tau,
                        &disturbance.value(s),
                    );
                    SVector::<f64, 6>::from_iterator(eta_dot.iter().chain(nu_dot.iter()).copied())
                },
                plant_t + j as f64 * h,
                &p,
                h,
            );
        }
        next_plant = Some(p);
        plant_t += period;
        reference.advance(period).unwrap();
        samples += 1;
    }
    samples
}

#[test]
fn every_corpus_case_replays_bit_for_bit_in_this_build() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../golden/conformance");
    let mut cases = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let case = parse(&name, &std::fs::read_to_string(&path).unwrap());
        assert_eq!(replay(&case) as f64, case.one("samples"), "{name}");
        cases += 1;
    }
    assert_eq!(cases, 19, "the corpus has 19 cases");
}
