//! The filter models a user selects by name (one parser for the CLI, fusiond
//! and the files): `realistic` (the default: the paper's 23 states plus the
//! car states of (L.3a) and the measured row noise of (L.10a)-(L.10d)),
//! `paper` (the paper's 23-state filter as printed, white row noise) and
//! `traditional` (the paper's ref. [13], 21 states).
use crate::calib::LdvModelKind;
use crate::ldv_filter::LdvFilterConfig;

/// A named filter model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FilterModel {
    /// Carrier-centre model with the car states and measured row noise.
    #[default]
    Realistic,
    /// The paper's 23-state carrier-centre filter.
    Paper,
    /// The traditional model (paper ref. [13]).
    Traditional,
}

impl std::str::FromStr for FilterModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "realistic" => Ok(Self::Realistic),
            // The paper's model was called by its measurement model before.
            "paper" | "carrier-centre" | "carrier-center" => Ok(Self::Paper),
            "traditional" => Ok(Self::Traditional),
            o => Err(format!(
                "unknown model '{o}' (expected realistic, paper or traditional)"
            )),
        }
    }
}

impl FilterModel {
    /// Name used in files and output.
    pub fn name(self) -> &'static str {
        match self {
            Self::Realistic => "realistic",
            Self::Paper => "paper",
            Self::Traditional => "traditional",
        }
    }

    /// The filter configuration of this model (priors, noise and options
    /// at their defaults).
    pub fn config(self) -> LdvFilterConfig {
        match self {
            Self::Realistic => LdvFilterConfig::default(),
            Self::Paper => LdvFilterConfig::paper(),
            Self::Traditional => {
                let mut c = LdvFilterConfig::paper();
                c.meas.model = LdvModelKind::Traditional;
                c
            }
        }
    }

    /// The model a configuration is (by its options).
    pub fn of(c: &LdvFilterConfig) -> Self {
        if c.meas.model == LdvModelKind::Traditional {
            Self::Traditional
        } else if c.meas.car_states {
            Self::Realistic
        } else {
            Self::Paper
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_aliases_parse() {
        for m in [
            FilterModel::Realistic,
            FilterModel::Paper,
            FilterModel::Traditional,
        ] {
            assert_eq!(m.name().parse::<FilterModel>(), Ok(m));
            assert_eq!(FilterModel::of(&m.config()), m);
        }
        assert_eq!(
            "carrier-centre".parse::<FilterModel>(),
            Ok(FilterModel::Paper)
        );
        assert!("ideal"
            .parse::<FilterModel>()
            .unwrap_err()
            .contains("realistic"));
        assert!(FilterModel::Realistic.config().any_car_state());
        assert!(!FilterModel::Paper.config().any_car_state());
    }
}
