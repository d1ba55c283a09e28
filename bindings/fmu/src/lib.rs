//! # asv-fixed-time-fmu
//!
//! Two FMI 2.0 co-simulation FMUs from one shared object:
//!
//! - **`AsvFixedTimeController`**, the sampled controller: one law of Cui &
//!   Sun (2020), ISMC (24), FTDO-ISMC (29)–(31) or FTUO-ISMC (36)–(39),
//!   chosen by a parameter, with its gains, the sampling period and the
//!   timing (one period of delay, right under any master order, or direct
//!   feedthrough for a Gauss–Seidel master) as parameters, η and ν as
//!   inputs, and τ and the sliding surface s of (22) as outputs. The desired
//!   trajectory (13)–(14) is the FMU's own reference model, or inputs η_d,
//!   ν_d, τ_d (parameter `own_reference`). The law's model is CyberShip II.
//! - **`AsvCyberShip2`**, the plant (6)–(7) with (10)–(12) under the
//!   disturbance (42): τ in, η and ν out, RK4 inside.
//!
//! | module | |
//! |---|---|
//! | [`variable`] | a variable of a model description, the GUID of a table |
//! | [`variables`], [`vessel_variables`] | each model's variables and value references |
//! | [`slave`] | the two models behind one interface; the state machine |
//! | [`instance`] | a controller instance: parameters, the controller, the step |
//! | [`vessel`] | a vessel instance: the plant and its RK4 step |
//! | [`fmi2`] | the FMI 2.0 C functions: instances, steps, FMU states, logging |
//! | [`fmi2_values`] | the FMI 2.0 get and set functions |
//! | [`model_description`] | `modelDescription.xml` of either model |
//!
//! `python3 bindings/fmu/build_fmu.py` builds `target/fmu/AsvFixedTimeController.fmu`
//! and `target/fmu/AsvCyberShip2.fmu`.
#![warn(missing_docs)]
#![warn(clippy::missing_errors_doc)]

pub mod fmi2;
pub mod fmi2_values;
pub mod instance;
pub mod model_description;
pub mod slave;
pub mod variable;
pub mod variables;
pub mod vessel;
pub mod vessel_variables;
