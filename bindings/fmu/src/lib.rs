//! # asv-fixed-time-fmu
//!
//! An FMI 2.0 co-simulation FMU of the sampled controller: one law of Cui &
//! Sun (2020), ISMC (24), FTDO-ISMC (29)–(31) or FTUO-ISMC (36)–(39), chosen
//! by a parameter, with its gains and the sampling period as parameters, η
//! and ν as inputs, and τ and the sliding surface s of (22) as outputs. The
//! desired trajectory (13)–(14) is the FMU's own reference model, or inputs
//! η_d, ν_d, τ_d (parameter `own_reference`). The model is CyberShip II.
//!
//! | module | |
//! |---|---|
//! | [`variables`] | the variables and value references, which `modelDescription.xml` lists |
//! | [`instance`] | one instance: parameters, the controller, the co-simulation step |
//! | [`fmi2`] | the FMI 2.0 C functions: instances, steps, FMU states |
//! | [`fmi2_values`] | the FMI 2.0 get and set functions |
//! | [`model_description`] | `modelDescription.xml` from [`variables`] |
//!
//! `python3 bindings/fmu/build_fmu.py` builds `target/fmu/AsvFixedTimeController.fmu`.
#![warn(missing_docs)]

pub mod fmi2;
pub mod fmi2_values;
pub mod instance;
pub mod model_description;
pub mod variables;

/// The model's GUID; `fmi2Instantiate` refuses any other.
pub const GUID: &str = "{7c2f0b5e-4d3a-4b8e-9f61-3a1d2c5e8b70}";
/// The model identifier: the binary's name in the FMU.
pub const MODEL_IDENTIFIER: &str = "AsvFixedTimeController";
