//! Scenario files: the YAML schema, the built-in canonical scenario, `--set`
//! overrides, and validation with named errors. Units are in the key names
//! (`_pa`, `_mm`, `_um`, `_s`, `_c`); docs/scenario.md documents every key.

use crate::contact::{ContactError, ContactInput, Readings};
use crate::material::{Elastic, FilmLaw, Gradation, Prony, RangeError, Wlf};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The canonical scenario (AC 16 PD 70/100 as in the paper), built in.
pub const CANONICAL_YAML: &str = include_str!("../scenarios/canonical.yaml");

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A label for outputs (never interpolated into engine decks).
    pub name: String,
    /// The aggregate particles.
    pub particle: Particle,
    /// The sieve curve (eqn 24).
    pub gradation: Gradation,
    /// The bitumen film on each particle.
    pub film: Film,
    /// The bitumen matrix (eqns 1, 2, 25, mastic factor).
    pub matrix: Matrix,
    /// The interface between two particles in the two-particle model.
    pub interface: Interface,
    /// Named readings of the ambiguous equations.
    pub readings: Readings,
    /// The Marshall specimen and its packing.
    pub specimen: crate::specimen::SpecimenConfig,
    /// The connection-element network.
    pub network: crate::network::NetworkConfig,
    /// The virtual Marshall test.
    pub marshall: crate::marshall::MarshallConfig,
}

/// Particle solid and size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Particle {
    /// Young's modulus E, Pa (granite: 3e10).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν (granite: 0.25).
    pub poisson_ratio: f64,
    /// Mean particle diameter D for the two-particle model, mm; `null` → eqn (24)
    /// on `gradation`.
    pub diameter_mm: Option<f64>,
}

/// Bitumen film.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Film {
    /// Film thickness δ, µm (Table 2: 0, 4, 12, 50); `null` → eqn (3) for D.
    pub thickness_um: Option<f64>,
    /// Film Young's modulus E_f, Pa (Fig 5: 4e6, 4e7, 4e8).
    pub youngs_modulus_pa: f64,
    /// Film Poisson's ratio ν_f (not stated; assumed = ν_m = 0.46).
    pub poisson_ratio: f64,
    /// Eqn (3) constants.
    pub law: FilmLaw,
}

/// Bitumen matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Matrix {
    /// Prony series of the binder at the reference temperature (eqn 1, Table 1).
    pub binder: Prony,
    /// Poisson's ratio ν_m (0.46).
    pub poisson_ratio: f64,
    /// WLF constants (eqn 2).
    pub wlf: Wlf,
    /// Test temperature, °C (Marshall: 60).
    pub temperature_c: f64,
    /// Mastic stiffening factor (Fig 10; AC 16: 2).
    pub mastic_factor: f64,
    /// Particle volume fraction k of eqn (25) (0.77).
    pub particle_volume_fraction: f64,
}

/// Interface of the two-particle model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interface {
    /// Gap between the bare particles Lg0, mm.
    pub gap_mm: f64,
    /// Interface (matrix bond) Young's modulus E_b, Pa.
    pub youngs_modulus_pa: f64,
    /// Where the two values above come from.
    pub provenance: String,
}

/// Why a scenario could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario file {path}: {source}")]
    Read {
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Malformed YAML, a wrong type, or an unknown key.
    #[error("scenario {origin}: {message}")]
    Yaml {
        /// File name or "built-in canonical".
        origin: String,
        /// serde's message (names the key and, for unknown keys, the allowed ones).
        message: String,
    },
    /// A malformed `--set`.
    #[error("--set {arg}: {message}")]
    Set {
        /// The argument as given.
        arg: String,
        /// What is wrong.
        message: String,
    },
    /// A value outside its range.
    #[error(transparent)]
    Range(#[from] RangeError),
    /// The specimen section is inconsistent.
    #[error(transparent)]
    Specimen(crate::specimen::SpecimenError),
    /// The contact inputs are inconsistent (e.g. film thicker than the gap).
    #[error(transparent)]
    Contact(#[from] ContactError),
}

impl Scenario {
    /// The built-in canonical scenario.
    pub fn canonical() -> Self {
        Self::from_yaml("built-in canonical", CANONICAL_YAML, &[])
            .expect("canonical scenario is valid")
    }

    /// Parse YAML text laid over the canonical scenario (keys it does not
    /// give keep their canonical values), apply `--set key=value`
    /// overrides, validate.
    pub fn from_yaml(origin: &str, text: &str, sets: &[String]) -> Result<Self, ScenarioError> {
        let yerr = |e: serde_yaml::Error| ScenarioError::Yaml {
            origin: origin.to_owned(),
            message: e.to_string(),
        };
        let mut value: serde_yaml::Value = serde_yaml::from_str(CANONICAL_YAML).map_err(yerr)?;
        let user: serde_yaml::Value = serde_yaml::from_str(text).map_err(yerr)?;
        match user {
            serde_yaml::Value::Mapping(_) => merge(&mut value, user),
            serde_yaml::Value::Null => {}
            _ => {
                return Err(ScenarioError::Yaml {
                    origin: origin.to_owned(),
                    message: "a scenario must be a YAML mapping of sections".into(),
                });
            }
        }
        for s in sets {
            apply_set(&mut value, s)?;
        }
        let sc: Scenario = serde_yaml::from_value(value).map_err(|e| ScenarioError::Yaml {
            origin: origin.to_owned(),
            message: e.to_string(),
        })?;
        sc.validate()?;
        Ok(sc)
    }

    /// Load from a file, or the canonical scenario when `path` is `None`.
    pub fn load(path: Option<&Path>, sets: &[String]) -> Result<Self, ScenarioError> {
        match path {
            None => Self::from_yaml("built-in canonical", CANONICAL_YAML, sets),
            Some(p) => {
                let text = std::fs::read_to_string(p).map_err(|e| ScenarioError::Read {
                    path: p.display().to_string(),
                    source: e,
                })?;
                Self::from_yaml(&p.display().to_string(), &text, sets)
            }
        }
    }

    /// Check every range (named keys).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        Elastic::new(
            "particle",
            self.particle.youngs_modulus_pa,
            self.particle.poisson_ratio,
        )?;
        if let Some(d) = self.particle.diameter_mm {
            crate::material::require_positive("particle.diameter_mm", d)?;
        }
        self.gradation.validate("gradation")?;
        Elastic::new("film", self.film.youngs_modulus_pa, self.film.poisson_ratio)?;
        if let Some(t) = self.film.thickness_um {
            if !(t.is_finite() && t >= 0.0) {
                return Err(RangeError::new("film.thickness_um", t, "[0, +inf) um").into());
            }
        }
        self.film.law.validate("film.law")?;
        self.matrix.binder.validate("matrix.binder")?;
        Elastic::new("matrix", 1.0, self.matrix.poisson_ratio)?;
        self.matrix.wlf.validate("matrix.wlf")?;
        self.matrix
            .wlf
            .validate_temperature("matrix.temperature_c", self.matrix.temperature_c)?;
        crate::material::require_positive("matrix.mastic_factor", self.matrix.mastic_factor)?;
        let k = self.matrix.particle_volume_fraction;
        if !(k.is_finite() && k > 0.0 && k < 1.0) {
            return Err(RangeError::new("matrix.particle_volume_fraction", k, "(0, 1)").into());
        }
        crate::material::require_positive("interface.gap_mm", self.interface.gap_mm)?;
        crate::material::require_positive(
            "interface.youngs_modulus_pa",
            self.interface.youngs_modulus_pa,
        )?;
        self.contact_input().validate()?;
        Ok(())
    }

    /// Mean particle diameter D, mm: the given value, or eqn (24).
    pub fn diameter_mm(&self) -> f64 {
        self.particle
            .diameter_mm
            .unwrap_or_else(|| self.gradation.mean_diameter_mm())
    }

    /// Film thickness δ, µm: the given value, or eqn (3) for D.
    pub fn film_thickness_um(&self) -> f64 {
        self.film
            .thickness_um
            .unwrap_or_else(|| self.film.law.thickness_um(self.diameter_mm()))
    }

    /// Eqn (25): matrix thickness h, mm, for the mean radius and volume fraction.
    pub fn matrix_thickness_mm(&self) -> f64 {
        crate::material::matrix::matrix_thickness(
            0.5 * self.diameter_mm(),
            self.matrix.particle_volume_fraction,
        )
    }

    /// The two-particle model inputs in SI units.
    pub fn contact_input(&self) -> ContactInput {
        ContactInput {
            rp_m: 0.5e-3 * self.diameter_mm(),
            particle: Elastic {
                youngs_modulus_pa: self.particle.youngs_modulus_pa,
                poisson_ratio: self.particle.poisson_ratio,
            },
            delta_m: 1e-6 * self.film_thickness_um(),
            film: Elastic {
                youngs_modulus_pa: self.film.youngs_modulus_pa,
                poisson_ratio: self.film.poisson_ratio,
            },
            bond: Elastic {
                youngs_modulus_pa: self.interface.youngs_modulus_pa,
                poisson_ratio: self.matrix.poisson_ratio,
            },
            gap0_m: 1e-3 * self.interface.gap_mm,
            readings: self.readings,
        }
    }
}

/// Lay `over` onto `base`: mappings merge key by key, anything else replaces.
fn merge(base: &mut serde_yaml::Value, over: serde_yaml::Value) {
    match (base, over) {
        (serde_yaml::Value::Mapping(b), serde_yaml::Value::Mapping(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

/// Apply one `key.path=value` override; the value is read as YAML.
fn apply_set(root: &mut serde_yaml::Value, arg: &str) -> Result<(), ScenarioError> {
    let err = |m: &str| ScenarioError::Set {
        arg: arg.to_owned(),
        message: m.to_owned(),
    };
    let (key, val) = arg
        .split_once('=')
        .ok_or_else(|| err("expected KEY=VALUE, e.g. film.thickness_um=12"))?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(err("empty key or key segment"));
    }
    let value: serde_yaml::Value =
        serde_yaml::from_str(val).map_err(|e| err(&format!("value is not valid YAML: {e}")))?;
    let mut cur = root;
    let parts: Vec<&str> = key.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        let map = cur
            .as_mapping_mut()
            .ok_or_else(|| err(&format!("`{}` is not a section", parts[..i].join("."))))?;
        let k = serde_yaml::Value::String((*part).to_owned());
        if i + 1 == parts.len() {
            map.insert(k, value);
            return Ok(());
        }
        if !map.contains_key(&k) {
            map.insert(k.clone(), serde_yaml::Value::Mapping(Default::default()));
        }
        cur = map.get_mut(&k).expect("inserted above");
    }
    Ok(())
}
