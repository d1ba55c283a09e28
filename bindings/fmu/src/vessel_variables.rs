//! The vessel FMU's variables: CyberShip II (6)–(7) with (10)–(12) driven
//! by τ, under the disturbance (42) (its amplitudes, frequencies and phases
//! parameters) plus an external disturbance input; η and ν out; the
//! initial state and the RK4 sub-step as parameters. Defaults are Section
//! 5.3's plant.

use crate::variable::{real, vector, Variable};

/// τ, the thrust (inputs, held over each communication step): 0–2.
pub const TAU: u32 = 0;
/// An external disturbance added to (42) (inputs): 3–5.
pub const EXTERNAL: u32 = 3;
/// η (outputs): 100–102.
pub const ETA: u32 = 100;
/// ν (outputs): 103–105.
pub const NU: u32 = 103;
/// η(t₀), ν(t₀), parameters: 200–205.
pub const START: u32 = 200;
/// The largest RK4 sub-step (s), parameter: 206.
pub const MAX_STEP: u32 = 206;
/// aᵢ, ωᵢ, φᵢ of (42) d_i = aᵢ sin(ωᵢ t + φᵢ), parameters: 207–215.
pub const DISTURBANCE: u32 = 207;

/// Every variable, in value-reference order.
pub fn variables() -> Vec<Variable> {
    use core::f64::consts::PI;
    const POSE: [&str; 3] = ["m", "m", "rad"];
    const VELOCITY: [&str; 3] = ["m/s", "m/s", "rad/s"];
    const FORCE: [&str; 3] = ["N", "N", "N.m"];
    let input = ("input", "continuous");
    let output = ("output", "continuous");
    let fixed = ("parameter", "fixed");
    let mut v = Vec::new();
    let held = "thrust tau of (6)-(7), held over the communication step";
    vector(&mut v, "tau", TAU, input, FORCE, Some([0.0; 3]), held);
    let external = "external disturbance added to (42), held over the step";
    vector(
        &mut v,
        "tau_ext",
        EXTERNAL,
        input,
        FORCE,
        Some([0.0; 3]),
        external,
    );
    vector(
        &mut v,
        "eta",
        ETA,
        output,
        POSE,
        None,
        "pose eta = [x, y, phi] (6)",
    );
    vector(
        &mut v,
        "nu",
        NU,
        output,
        VELOCITY,
        None,
        "velocity nu = [u, v, r] (7)",
    );
    let eta0 = [2.0, 1.0, PI / 2.0];
    vector(
        &mut v,
        "eta0",
        START,
        fixed,
        POSE,
        Some(eta0),
        "eta at the start time",
    );
    vector(
        &mut v,
        "nu0",
        START + 3,
        fixed,
        VELOCITY,
        Some([0.0; 3]),
        "nu at the start time",
    );
    v.push(real(
        "max_step",
        MAX_STEP,
        "s",
        1e-3,
        "largest RK4 sub-step: a step of h takes ceil(h/max_step) equal sub-steps",
    ));
    let paper = [
        ("disturbance_amplitude", FORCE, [9.0, 6.0, 3.0]),
        (
            "disturbance_frequency",
            ["rad/s"; 3],
            [0.1 * PI, 0.3 * PI, 0.2 * PI],
        ),
        (
            "disturbance_phase",
            ["rad"; 3],
            [-PI / 5.0, PI / 6.0, PI / 3.0],
        ),
    ];
    for (k, (name, unit, start)) in paper.into_iter().enumerate() {
        vector(
            &mut v,
            name,
            DISTURBANCE + 3 * k as u32,
            fixed,
            unit,
            Some(start),
            "of (42), d_i = a_i sin(w_i t + phi_i); amplitude 0 switches it off",
        );
    }
    v
}
