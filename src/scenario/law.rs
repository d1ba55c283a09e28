//! A scenario's law with the observer it runs: [`LawSpec`], one tagged
//! value, so that a law without its observer gains, or gains beside a law
//! that does not use them, cannot be written; and [`Law`], the five names a
//! scenario file and the summary use.

use serde::{Deserialize, Serialize};

use crate::control::{ObserverGains, ObserverLaw, UniformObserverGains};

/// Which control law of Section 4 a scenario runs, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Law {
    /// ISMC, eq. (24).
    #[serde(rename = "ismc")]
    Ismc,
    /// FTDO-ISMC, eqs. (29), (31).
    #[serde(rename = "ftdo-ismc")]
    FtdoIsmc,
    /// FTUO-ISMC, eqs. (37), (39).
    #[serde(rename = "ftuo-ismc")]
    FtuoIsmc,
    /// FTDO-ISMC (31) with the uniform observer in the slots of (29)
    /// (beyond the paper; gains in `[uniform_observer]`).
    #[serde(rename = "ftdo-ismc-uniform")]
    FtdoIsmcUniform,
    /// FTUO-ISMC (39) with the uniform observer in the slots of (37)
    /// (beyond the paper; gains in `[uniform_observer]`).
    #[serde(rename = "ftuo-ismc-uniform")]
    FtuoIsmcUniform,
}

impl Law {
    /// The name used in scenario files and by [`crate::control::Analysis::name`].
    pub fn name(&self) -> &'static str {
        match self {
            Law::Ismc => "ismc",
            Law::FtdoIsmc => "ftdo-ismc",
            Law::FtuoIsmc => "ftuo-ismc",
            Law::FtdoIsmcUniform => "ftdo-ismc-uniform",
            Law::FtuoIsmcUniform => "ftuo-ismc-uniform",
        }
    }
}

/// A scenario's law and, for the observer laws, the observer in its slots:
/// the paper's (29)/(37) with `[observer]` gains, or the uniform observer
/// with `[uniform_observer]` gains (beyond the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LawSpec {
    /// ISMC (24): no observer.
    Ismc,
    /// FTDO-ISMC (31) with the observer of (29) or the uniform one.
    FtdoIsmc(ObserverLaw),
    /// FTUO-ISMC (39) with the observer of (37) or the uniform one.
    FtuoIsmc(ObserverLaw),
}

impl LawSpec {
    /// The law's name as a scenario file writes it.
    pub fn kind(&self) -> Law {
        match self {
            LawSpec::Ismc => Law::Ismc,
            LawSpec::FtdoIsmc(ObserverLaw::Paper(_)) => Law::FtdoIsmc,
            LawSpec::FtuoIsmc(ObserverLaw::Paper(_)) => Law::FtuoIsmc,
            LawSpec::FtdoIsmc(ObserverLaw::Uniform(_)) => Law::FtdoIsmcUniform,
            LawSpec::FtuoIsmc(ObserverLaw::Uniform(_)) => Law::FtuoIsmcUniform,
        }
    }

    /// [`Law::name`] of [`Self::kind`].
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// The observer the law runs, if it has one.
    pub fn observer(&self) -> Option<ObserverLaw> {
        match self {
            LawSpec::Ismc => None,
            LawSpec::FtdoIsmc(o) | LawSpec::FtuoIsmc(o) => Some(*o),
        }
    }

    /// The observer, to change its gains in place.
    pub fn observer_mut(&mut self) -> Option<&mut ObserverLaw> {
        match self {
            LawSpec::Ismc => None,
            LawSpec::FtdoIsmc(o) | LawSpec::FtuoIsmc(o) => Some(o),
        }
    }

    /// The gains of the paper's observer (29)/(37), if the law runs it.
    pub fn paper_observer(&self) -> Option<ObserverGains> {
        match self.observer() {
            Some(ObserverLaw::Paper(g)) => Some(g),
            _ => None,
        }
    }

    /// The paper's observer gains, to change in place.
    pub fn paper_observer_mut(&mut self) -> Option<&mut ObserverGains> {
        match self.observer_mut() {
            Some(ObserverLaw::Paper(g)) => Some(g),
            _ => None,
        }
    }

    /// The uniform observer's gains, to change in place.
    pub fn uniform_observer_mut(&mut self) -> Option<&mut UniformObserverGains> {
        match self.observer_mut() {
            Some(ObserverLaw::Uniform(g)) => Some(g),
            _ => None,
        }
    }

    /// The gains of the uniform observer, if the law runs it.
    pub fn uniform_observer(&self) -> Option<UniformObserverGains> {
        match self.observer() {
            Some(ObserverLaw::Uniform(g)) => Some(g),
            _ => None,
        }
    }

    /// The law `kind` with the tables a scenario file gave, or what is
    /// wrong with them: a table the law needs and the file lacks, or one it
    /// does not use.
    ///
    /// # Errors
    ///
    /// [`LawTableError`] naming the table: [`TableProblem::Missing`] for one
    /// the law needs and lacks, [`TableProblem::Unused`] for one it does not use.
    pub fn from_tables(
        kind: Law,
        observer: Option<ObserverGains>,
        uniform_observer: Option<UniformObserverGains>,
    ) -> Result<Self, LawTableError> {
        let error = |table, problem| LawTableError {
            law: kind,
            table,
            problem,
        };
        let paper = |o: Option<ObserverGains>| {
            if uniform_observer.is_some() {
                return Err(error("uniform_observer", TableProblem::Unused));
            }
            o.map(ObserverLaw::Paper)
                .ok_or(error("observer", TableProblem::Missing))
        };
        let uniform = || {
            if observer.is_some() {
                return Err(error("observer", TableProblem::Unused));
            }
            uniform_observer
                .map(ObserverLaw::Uniform)
                .ok_or(error("uniform_observer", TableProblem::Missing))
        };
        Ok(match kind {
            Law::Ismc => match (observer, uniform_observer) {
                (Some(_), _) => return Err(error("observer", TableProblem::Unused)),
                (_, Some(_)) => return Err(error("uniform_observer", TableProblem::Unused)),
                (None, None) => LawSpec::Ismc,
            },
            Law::FtdoIsmc => LawSpec::FtdoIsmc(paper(observer)?),
            Law::FtuoIsmc => LawSpec::FtuoIsmc(paper(observer)?),
            Law::FtdoIsmcUniform => LawSpec::FtdoIsmc(uniform()?),
            Law::FtuoIsmcUniform => LawSpec::FtuoIsmc(uniform()?),
        })
    }
}

/// What is wrong with an observer table of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TableProblem {
    /// The law needs the table and the file does not have it.
    Missing,
    /// The file has the table and the law does not use it.
    Unused,
}

/// A scenario file's law and observer tables that do not go together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.message())]
pub struct LawTableError {
    /// The file's `law`.
    pub law: Law,
    /// The table: `observer` or `uniform_observer`.
    pub table: &'static str,
    /// Missing or unused.
    pub problem: TableProblem,
}

impl LawTableError {
    fn message(&self) -> String {
        let law = self.law.name();
        match self.problem {
            TableProblem::Missing => {
                let article = if self.table == "observer" { "an" } else { "a" };
                format!("the law {law} needs {article} [{}] table", self.table)
            }
            TableProblem::Unused => format!(
                "[{}]: the law {law} does not use this table: remove it",
                self.table
            ),
        }
    }
}
