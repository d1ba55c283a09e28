//! The Section 5 presets (errata R3): the paper's five runs and the two
//! uniform-observer reruns beyond it.

use crate::control::{FixedTimeGains, ObserverGains, ReachingGains, UniformObserverGains};
use crate::reference::PeriodicThrust;
use crate::sim::InitialConditions;
use crate::vessel::VesselParams;

use super::*;

impl Scenario {
    /// The Section 5 preset `name` (one of [`SECTION5_RUNS`]).
    pub fn preset(name: &str) -> Option<Scenario> {
        let k5 = |rho| FixedTimeGains::uniform(rho, 5.0);
        let reach = |xi, alpha| ReachingGains {
            xi_1: xi,
            xi_2: xi,
            alpha,
            beta: 2.0,
        };
        let base =
            |name: &str, law, fixed_time, reaching, observer, initial, disturbance| Scenario {
                name: name.to_string(),
                law,
                vessel: VesselParams::cybership2(),
                fixed_time,
                reaching,
                observer,
                uniform_observer: None,
                plant: None,
                initial,
                disturbance,
                reference: PeriodicThrust::paper(),
                sim: SECTION5_SIM,
                actuator: None,
                noise: None,
            };
        let case1 = InitialConditions::case1();
        Some(match name {
            "ismc-case1" => base(
                name,
                Law::Ismc,
                k5(0.7),
                reach(3.0, 0.5),
                None,
                case1,
                DisturbanceSpec::None,
            ),
            "ismc-case2" => base(
                name,
                Law::Ismc,
                k5(0.7),
                reach(3.0, 0.5),
                None,
                InitialConditions::case2(),
                DisturbanceSpec::None,
            ),
            // 5.2's ISMC under d(t), with FTDO-ISMC's controller gains, so the
            // disturbance estimate is the only difference.
            "ismc-disturbed" => base(
                name,
                Law::Ismc,
                k5(0.7),
                reach(4.0, 0.5),
                None,
                case1,
                DisturbanceSpec::paper(),
            ),
            "ftdo-ismc" => base(
                name,
                Law::FtdoIsmc,
                k5(0.7),
                reach(4.0, 0.5),
                Some(ObserverGains::section_5_2()),
                case1,
                DisturbanceSpec::paper(),
            ),
            "ftuo-ismc" => base(
                name,
                Law::FtuoIsmc,
                k5(0.3),
                reach(4.0, 0.1),
                Some(ObserverGains::section_5_3()),
                case1,
                DisturbanceSpec::paper(),
            ),
            "ftdo-ismc-uniform" | "ftuo-ismc-uniform" => {
                let paper = Scenario::preset(name.trim_end_matches("-uniform"))?;
                let gains = UniformObserverGains::matching(&paper.observer?).ok()?;
                Scenario {
                    name: name.to_string(),
                    law: if paper.law == Law::FtdoIsmc {
                        Law::FtdoIsmcUniform
                    } else {
                        Law::FtuoIsmcUniform
                    },
                    observer: None,
                    uniform_observer: Some(gains),
                    ..paper
                }
            }
            _ => return None,
        })
    }
}
