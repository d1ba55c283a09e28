//! The Section 5 presets (errata R3): the paper's five runs and the two
//! uniform-observer reruns beyond it.

use crate::control::{
    FixedTimeGains, ObserverGains, ObserverLaw, ReachingGains, UniformObserverGains,
};
use crate::reference::PeriodicThrust;
use crate::sim::InitialConditions;
use crate::vessel::VesselParams;

use super::*;

/// The runs of Section 5 and the two uniform-observer reruns beyond it: the
/// identity of a preset run, by type. Its name (`ismc-case1`, …) is what
/// scenario and study files, the CLI and the report use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Section 5.1, case 1: the ISMC (24) from η(0) = [2, 1, π/2].
    IsmcCase1,
    /// Section 5.1, case 2: the ISMC from a second initial state.
    IsmcCase2,
    /// Section 5.2's disturbance under the ISMC alone.
    IsmcDisturbed,
    /// Section 5.2: FTDO-ISMC (31) under the disturbance (42).
    FtdoIsmc,
    /// Section 5.3: FTUO-ISMC (39) under the disturbance (42).
    FtuoIsmc,
    /// Beyond the paper: 5.2 with the uniform observer.
    FtdoIsmcUniform,
    /// Beyond the paper: 5.3 with the uniform observer.
    FtuoIsmcUniform,
}

impl Preset {
    /// Every preset, in report order.
    pub const ALL: [Preset; 7] = [
        Preset::IsmcCase1,
        Preset::IsmcCase2,
        Preset::IsmcDisturbed,
        Preset::FtdoIsmc,
        Preset::FtuoIsmc,
        Preset::FtdoIsmcUniform,
        Preset::FtuoIsmcUniform,
    ];

    /// The preset's name, as in the files and the report.
    pub const fn name(self) -> &'static str {
        match self {
            Preset::IsmcCase1 => "ismc-case1",
            Preset::IsmcCase2 => "ismc-case2",
            Preset::IsmcDisturbed => "ismc-disturbed",
            Preset::FtdoIsmc => "ftdo-ismc",
            Preset::FtuoIsmc => "ftuo-ismc",
            Preset::FtdoIsmcUniform => "ftdo-ismc-uniform",
            Preset::FtuoIsmcUniform => "ftuo-ismc-uniform",
        }
    }

    /// The preset named `name`, if any.
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }
}

impl core::fmt::Display for Preset {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl Scenario {
    /// The Section 5 preset `name` (one of [`Preset::ALL`]'s names).
    pub fn preset(name: &str) -> Option<Scenario> {
        Preset::from_name(name).map(Scenario::of)
    }

    /// The preset `preset`, built from the paper's values (errata R3).
    pub fn of(preset: Preset) -> Scenario {
        let k5 = |rho| FixedTimeGains::uniform(rho, 5.0);
        let reach = |xi, alpha| ReachingGains {
            xi_1: xi,
            xi_2: xi,
            alpha,
            beta: 2.0,
        };
        let base = |name: &str, law, fixed_time, reaching, initial, disturbance| Scenario {
            name: name.to_string(),
            law,
            vessel: VesselParams::cybership2(),
            fixed_time,
            reaching,
            plant: None,
            initial,
            disturbance,
            reference: PeriodicThrust::paper(),
            sim: SECTION5_SIM,
            actuator: None,
            noise: None,
        };
        let case1 = InitialConditions::case1();
        match preset {
            Preset::IsmcCase1 => base(
                preset.name(),
                LawSpec::Ismc,
                k5(0.7),
                reach(3.0, 0.5),
                case1,
                DisturbanceSpec::None,
            ),
            Preset::IsmcCase2 => base(
                preset.name(),
                LawSpec::Ismc,
                k5(0.7),
                reach(3.0, 0.5),
                InitialConditions::case2(),
                DisturbanceSpec::None,
            ),
            // 5.2's ISMC under d(t), with FTDO-ISMC's controller gains, so the
            // disturbance estimate is the only difference.
            Preset::IsmcDisturbed => base(
                preset.name(),
                LawSpec::Ismc,
                k5(0.7),
                reach(4.0, 0.5),
                case1,
                DisturbanceSpec::paper(),
            ),
            Preset::FtdoIsmc => base(
                preset.name(),
                LawSpec::FtdoIsmc(ObserverLaw::Paper(ObserverGains::section_5_2())),
                k5(0.7),
                reach(4.0, 0.5),
                case1,
                DisturbanceSpec::paper(),
            ),
            Preset::FtuoIsmc => base(
                preset.name(),
                LawSpec::FtuoIsmc(ObserverLaw::Paper(ObserverGains::section_5_3())),
                k5(0.3),
                reach(4.0, 0.1),
                case1,
                DisturbanceSpec::paper(),
            ),
            Preset::FtdoIsmcUniform | Preset::FtuoIsmcUniform => {
                let paper = Scenario::of(if preset == Preset::FtdoIsmcUniform {
                    Preset::FtdoIsmc
                } else {
                    Preset::FtuoIsmc
                });
                let paper_gains = paper
                    .law
                    .paper_observer()
                    .unwrap_or_else(ObserverGains::section_5_2);
                // Cannot fail: `matching` refuses gains that fail their own
                // validation or have λ₂ ≠ λ₁, and the paper's 5.2 and 5.3
                // gains pass it with λ₂ = λ₁ (tests/golden.rs runs both).
                let gains = UniformObserverGains::matching(&paper_gains)
                    .expect("the paper's observer gains match a uniform observer");
                Scenario {
                    name: preset.name().to_string(),
                    law: match paper.law {
                        LawSpec::FtdoIsmc(_) => LawSpec::FtdoIsmc(ObserverLaw::Uniform(gains)),
                        _ => LawSpec::FtuoIsmc(ObserverLaw::Uniform(gains)),
                    },
                    ..paper
                }
            }
        }
    }
}
