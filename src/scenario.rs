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
    /// The linear solver of every path and of the rigidity check (an
    /// extension; absent: `kind: auto`, the defaults of
    /// [`crate::solver::linear`]).
    #[serde(default)]
    pub solver: crate::solver::SolverConfig,
    /// Element failure (an extension, issue 14; absent: `law: none`, the
    /// paper's linear model). Written out only when switched on.
    #[serde(default, skip_serializing_if = "crate::failure::FailureConfig::is_off")]
    pub failure: crate::failure::FailureConfig,
    /// The indirect tensile test's protocol (an extension, issue 14; used by
    /// the `its` command). Written out only when it differs from the defaults.
    #[serde(default, skip_serializing_if = "crate::its::ItsConfig::is_default")]
    pub its: crate::its::ItsConfig,
    /// Mix volumetrics (extension, issue 13): with `specimen.volume_fraction:
    /// mix` they give the polydisperse packing's volume fraction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix: Option<crate::material::Mix>,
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
    /// Extension (issue 13): each particle's own film by eqn (3) from its
    /// diameter (needs `thickness_um: null` and `network.stiffness: two_particle`).
    #[serde(default)]
    pub per_particle: bool,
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

/// Largest scenario file read, bytes (the canonical scenario is ~3 kB).
pub const MAX_SCENARIO_BYTES: u64 = 1 << 20;
/// Deepest nesting of mappings and sequences accepted (the schema needs 4).
pub const MAX_NESTING: usize = 32;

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
    /// The file is larger than [`MAX_SCENARIO_BYTES`] or nests deeper than [`MAX_NESTING`].
    #[error("scenario {origin}: {what}")]
    Limit {
        /// File name.
        origin: String,
        /// Which limit, with its value.
        what: String,
    },
    /// Malformed YAML, a wrong type, an unknown key or a YAML tag.
    #[error("scenario {origin}{}: {message}", key.as_ref().map(|k| format!(": {k}")).unwrap_or_default())]
    Yaml {
        /// Where the text came from: the file (with its line when known),
        /// `--set K=V`, or "built-in canonical".
        origin: String,
        /// The dotted key where the error is, when known.
        key: Option<String>,
        /// serde's message (for unknown keys it lists the allowed ones).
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
    /// An error about one key (a value out of range, a film that fills the
    /// gap), with where its value came from.
    #[error("{source} ({origin})")]
    At {
        /// "set by --set K", "set in FILE line N", "the built-in canonical value".
        origin: String,
        /// The error.
        source: Box<ScenarioError>,
    },
    /// The specimen section is inconsistent.
    #[error(transparent)]
    Specimen(#[from] crate::specimen::SpecimenError),
    /// The contact inputs are inconsistent (e.g. film thicker than the gap).
    #[error(transparent)]
    Contact(#[from] ContactError),
}

/// The test a scenario is loaded for ([`Scenario::validate_for`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Test {
    /// The Marshall test (`marshall`, and every command but `its`).
    Marshall,
    /// The indirect tensile test (`its`), which does not read the
    /// stage-II window.
    Its,
}

impl Scenario {
    /// The built-in canonical scenario.
    pub fn canonical() -> Self {
        Self::from_yaml("built-in canonical", CANONICAL_YAML, &[])
            .expect("canonical scenario is valid")
    }

    /// Parse YAML text laid over the canonical scenario (keys it does not
    /// give keep their canonical values), apply `--set key=value`
    /// overrides (a mapping value merges like a file section), validate.
    ///
    /// # Errors
    ///
    /// `ScenarioError` naming the key (with the file line or the `--set`) when the scenario cannot be read, parsed or validated.
    pub fn from_yaml(origin: &str, text: &str, sets: &[String]) -> Result<Self, ScenarioError> {
        Self::from_yaml_for(origin, text, sets, Test::Marshall)
    }

    /// [`Scenario::from_yaml`] for the test that will read it
    /// ([`Scenario::validate_for`]).
    ///
    /// # Errors
    ///
    /// `ScenarioError` naming the key (with the file line or the `--set`) when the scenario cannot be read, parsed or validated.
    pub fn from_yaml_for(
        origin: &str,
        text: &str,
        sets: &[String],
        test: Test,
    ) -> Result<Self, ScenarioError> {
        let mut value = parse_text("built-in canonical", CANONICAL_YAML)?;
        let user = parse_text(origin, text)?;
        match user {
            serde_yaml::Value::Mapping(_) => merge(&mut value, user.clone()),
            serde_yaml::Value::Null => {}
            _ => {
                return Err(ScenarioError::Yaml {
                    origin: origin.to_owned(),
                    key: None,
                    message: "a scenario must be a YAML mapping of sections".into(),
                });
            }
        }
        for s in sets {
            apply_set(&mut value, s)?;
        }
        let mut sc: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
            let key = e.path().to_string();
            let key = (key != ".").then_some(key);
            ScenarioError::Yaml {
                origin: blame_origin(origin, text, &user, sets, key.as_deref()),
                key,
                message: user_words(&e.into_inner().to_string()),
            }
        })?;
        // A value out of range is blamed on where it came from.
        let located = |e: ScenarioError| {
            let field = match &e {
                ScenarioError::Range(r) => Some(r.field.as_str()),
                ScenarioError::Specimen(s) => s.field(),
                ScenarioError::Contact(c) => c.field(),
                _ => None,
            };
            match field.and_then(|f| value_origin(origin, text, &user, sets, f)) {
                Some(at) => ScenarioError::At {
                    origin: at,
                    source: Box::new(e),
                },
                None => e,
            }
        };
        sc.resolve().map_err(located)?;
        sc.validate_for(test).map_err(located)?;
        Ok(sc)
    }

    /// Derived keys: with `specimen.volume_fraction: mix`, the target volume
    /// fraction from the mix volumetrics (written into
    /// `specimen.target_volume_fraction`, so the resolved scenario shows it
    /// and re-reads to the same value).
    ///
    /// # Errors
    ///
    /// `ScenarioError` naming the key when the mix is missing or out of range.
    fn resolve(&mut self) -> Result<(), ScenarioError> {
        use crate::specimen::{Packing, VolumeFractionSource};
        if self.specimen.volume_fraction != VolumeFractionSource::Mix {
            return Ok(());
        }
        if self.specimen.packing != Packing::Polydisperse {
            return Err(RangeError::choice(
                "specimen.volume_fraction",
                "mix",
                "target unless specimen.packing = polydisperse (only that packing has a target fraction)",
            )
            .into());
        }
        let mix = self.mix.ok_or_else(|| {
            RangeError::choice(
                "specimen.volume_fraction",
                "mix",
                "target, or give the mix section (binder_content_percent, air_voids_percent, aggregate_density_kg_m3, binder_density_kg_m3)",
            )
        })?;
        mix.validate()?;
        // The sieve curve is read below: check it first (an empty or ragged
        // table must be a named error, not an index out of range).
        self.gradation.validate("gradation")?;
        self.specimen.target_volume_fraction = self
            .volumetrics()
            .map_or(self.specimen.target_volume_fraction, |v| {
                v.particle_volume_fraction
            });
        Ok(())
    }

    /// The mix volumetrics for the particles drawn (`None` without a `mix` section).
    pub fn volumetrics(&self) -> Option<crate::material::Volumetrics> {
        let dmin = crate::specimen::poly::smallest_mm(&self.specimen, &self.gradation);
        self.mix
            .map(|m| m.volumetrics(self.gradation.passing_at(dmin)))
    }

    /// Where the value of `field` came from, for this scenario as read from
    /// `path` (`None`: the canonical one) with `sets`: a key [`resolve`]
    /// derives says so; else "set in FILE line N", "set by --set K", "the
    /// built-in canonical value", "the default of the … section"; `None`
    /// when the key is given nowhere.
    ///
    /// [`resolve`]: Scenario::resolve
    pub fn origin_of(&self, path: Option<&Path>, sets: &[String], field: &str) -> Option<String> {
        if field == "specimen.target_volume_fraction"
            && self.specimen.volume_fraction == crate::specimen::VolumeFractionSource::Mix
        {
            return Some(
                "derived from the mix section: specimen.volume_fraction is mix".to_owned(),
            );
        }
        let (origin, text) = match path {
            None => ("built-in canonical".to_owned(), CANONICAL_YAML.to_owned()),
            Some(p) => (p.display().to_string(), std::fs::read_to_string(p).ok()?),
        };
        let user = parse_text(&origin, &text).ok()?;
        value_origin(&origin, &text, &user, sets, field)
    }

    /// Load from a file, or the canonical scenario when `path` is `None`.
    /// Files over [`MAX_SCENARIO_BYTES`] are refused without reading them whole.
    ///
    /// # Errors
    ///
    /// `ScenarioError` naming the key (with the file line or the `--set`) when the scenario cannot be read, parsed or validated.
    pub fn load(path: Option<&Path>, sets: &[String]) -> Result<Self, ScenarioError> {
        Self::load_for(path, sets, Test::Marshall)
    }

    /// [`Scenario::load`] for the test that will read it
    /// ([`Scenario::validate_for`]).
    ///
    /// # Errors
    ///
    /// `ScenarioError` naming the key (with the file line or the `--set`) when the scenario cannot be read, parsed or validated.
    pub fn load_for(
        path: Option<&Path>,
        sets: &[String],
        test: Test,
    ) -> Result<Self, ScenarioError> {
        match path {
            None => Self::from_yaml_for("built-in canonical", CANONICAL_YAML, sets, test),
            Some(p) => {
                use std::io::Read as _;
                let rerr = |e| ScenarioError::Read {
                    path: p.display().to_string(),
                    source: e,
                };
                let f = std::fs::File::open(p).map_err(rerr)?;
                let mut bytes = Vec::new();
                f.take(MAX_SCENARIO_BYTES + 1)
                    .read_to_end(&mut bytes)
                    .map_err(rerr)?;
                if bytes.len() as u64 > MAX_SCENARIO_BYTES {
                    return Err(ScenarioError::Limit {
                        origin: p.display().to_string(),
                        what: format!(
                            "larger than {MAX_SCENARIO_BYTES} bytes; a scenario lists a few keys (the canonical one is {} bytes)",
                            CANONICAL_YAML.len()
                        ),
                    });
                }
                let text = String::from_utf8(bytes).map_err(|e| ScenarioError::Yaml {
                    origin: p.display().to_string(),
                    key: None,
                    message: format!("not UTF-8 text: {e}"),
                })?;
                Self::from_yaml_for(&p.display().to_string(), &text, sets, test)
            }
        }
    }

    /// Check every section's ranges (named keys), in the order of the file,
    /// so that the first key blamed is the one at fault.
    ///
    /// # Errors
    ///
    /// `ScenarioError` naming the key (with the file line or the `--set`) when the scenario cannot be read, parsed or validated.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_for(Test::Marshall)
    }

    /// [`Scenario::validate`] for `test`: the indirect tensile test does not
    /// read `marshall.stage2_window_mm` (its strips run the stroke of
    /// `marshall.max_displacement_mm` and report no stage II), so the window
    /// is not checked against that stroke ([`crate::pipeline::its_as_run`]
    /// runs the whole stroke as the window).
    ///
    /// # Errors
    ///
    /// `ScenarioError` naming the key (with the file line or the `--set`) when the scenario cannot be read, parsed or validated.
    pub fn validate_for(&self, test: Test) -> Result<(), ScenarioError> {
        Elastic::new(
            "particle",
            self.particle.youngs_modulus_pa,
            self.particle.poisson_ratio,
        )?;
        if let Some(d) = self.particle.diameter_mm {
            crate::material::require_in("particle.diameter_mm", d, 1e-3, 1e3, "[0.001, 1000] mm")?;
        }
        self.gradation.validate("gradation")?;
        Elastic::new("film", self.film.youngs_modulus_pa, self.film.poisson_ratio)?;
        if let Some(t) = self.film.thickness_um {
            crate::material::require_in("film.thickness_um", t, 0.0, 1e4, "[0, 1e4] um")?;
        }
        self.film.law.validate("film.law")?;
        if self.film.thickness_um.is_none() {
            // Eqn (3) gives the film: it must land in the film's own range.
            let t = self.film_thickness_um();
            if !(t.is_finite() && (0.0..=1e4).contains(&t)) {
                return Err(RangeError::new(
                    "film.law.b",
                    self.film.law.b,
                    format!(
                        "values for which eqn (3) gives a film in [0, 1e4] um at D = {} mm (it gives {} um with film.law.m = {})",
                        crate::numfmt::fmt_num(self.particle_diameter_mm()),
                        crate::numfmt::fmt_num(t),
                        crate::numfmt::fmt_num(self.film.law.m)
                    ),
                )
                .into());
            }
        }
        if self.film.per_particle {
            if let Some(t) = self.film.thickness_um {
                return Err(RangeError::new(
                    "film.thickness_um",
                    t,
                    "null when film.per_particle = true (each particle's film is eqn (3) of its diameter)",
                )
                .into());
            }
            if self.network.stiffness != crate::network::StiffnessRule::TwoParticle {
                return Err(RangeError::choice(
                    "film.per_particle",
                    "true",
                    "false unless network.stiffness = two_particle (the only rule with a film per particle)",
                )
                .into());
            }
        }
        if let Some(m) = &self.mix {
            m.validate()?;
        }
        self.matrix.binder.validate("matrix.binder")?;
        Elastic::new("matrix", 1.0, self.matrix.poisson_ratio)?;
        self.matrix.wlf.validate("matrix.wlf")?;
        self.matrix
            .wlf
            .validate_temperature("matrix.temperature_c", self.matrix.temperature_c)?;
        crate::material::require_in(
            "matrix.mastic_factor",
            self.matrix.mastic_factor,
            f64::MIN_POSITIVE,
            1e3,
            "(0, 1000]",
        )?;
        let k = self.matrix.particle_volume_fraction;
        if !(k.is_finite() && k > 0.0 && k < 1.0) {
            return Err(RangeError::new("matrix.particle_volume_fraction", k, "(0, 1)").into());
        }
        crate::material::require_in(
            "interface.gap_mm",
            self.interface.gap_mm,
            1e-6,
            1e3,
            "[1e-6, 1000] mm",
        )?;
        crate::material::require_modulus(
            "interface.youngs_modulus_pa",
            self.interface.youngs_modulus_pa,
        )?;
        let d = self.particle_diameter_mm();
        if !(d.is_finite() && d > 0.0) {
            return Err(
                RangeError::new("gradation (eqn 24 mean diameter)", d, "(0, +inf) mm").into(),
            );
        }
        // The element stiffness itself: every phase finite (names the keys otherwise).
        crate::contact::element_stiffness(&self.contact_input())?;
        if self.specimen.packing == crate::specimen::Packing::Polydisperse {
            crate::specimen::poly::check_min_diameter(&self.specimen, &self.gradation)?;
        }
        crate::specimen::validate_with_diameter(
            &self.specimen,
            self.particle_diameter_mm() * 1e-3,
        )?;
        crate::network::validate(&self.network)?;
        match test {
            Test::Marshall => crate::marshall::validate(&self.marshall, self.specimen.diameter_mm)?,
            Test::Its => {
                // Not read, but written to the provenance: a number.
                for (i, v) in self.marshall.stage2_window_mm.iter().enumerate() {
                    if !v.is_finite() {
                        return Err(RangeError::new(
                            format!("marshall.stage2_window_mm[{i}]"),
                            *v,
                            "a finite number of mm (not read by its, but kept in its provenance)",
                        )
                        .into());
                    }
                }
                crate::marshall::validate(
                    &crate::marshall::MarshallConfig {
                        stage2_window_mm: [0.0, self.marshall.max_displacement_mm],
                        ..self.marshall.clone()
                    },
                    self.specimen.diameter_mm,
                )?;
            }
        }
        self.validate_marshall_modulus()?;
        self.solver.validate()?;
        crate::marshall::validate_failure(
            &self.marshall,
            &self.failure,
            self.specimen.diameter_mm,
        )?;
        self.its.validate(self.specimen.diameter_mm)?;
        self.matrix
            .wlf
            .validate_temperature("its.temperature_c", self.its.temperature_c)
            .map_err(|mut r| {
                // The shift's range within the test's own.
                r.allowed = format!("{}; within the its section's own [-30, 60] degC", r.allowed);
                r
            })?;
        Ok(())
    }

    /// The Marshall matrix modulus E(t) × `marshall.modulus_factor` stays a
    /// modulus ([1, 1e13] Pa) at every time: the element stiffness is the
    /// two-particle model at that interface modulus.
    fn validate_marshall_modulus(&self) -> Result<(), ScenarioError> {
        if self.marshall.modulus != crate::marshall::ModulusSource::Prony {
            return Ok(());
        }
        let e0 = self.matrix.binder.e0_pa;
        // Both forms of eqn (1) lie between E0 (1 − Σα) and E0.
        let lowest = e0 * (1.0 - self.matrix.binder.alpha_sum());
        let (lo, hi) = (
            crate::material::MIN_MODULUS_PA / lowest,
            crate::material::MAX_MODULUS_PA / e0,
        );
        let f = self.marshall.modulus_factor;
        if !(lo..=hi).contains(&f) {
            return Err(RangeError::new(
                "marshall.modulus_factor",
                f,
                format!(
                    "[{}, {}] with matrix.binder (the Marshall modulus factor x E(t) must stay in [1, 1e13] Pa)",
                    crate::numfmt::fmt_num(lo),
                    crate::numfmt::fmt_num(hi)
                ),
            )
            .into());
        }
        Ok(())
    }

    /// Mean particle diameter D, mm: the given value, or eqn (24) (not the
    /// cylinder's `specimen.diameter_mm`).
    pub fn particle_diameter_mm(&self) -> f64 {
        self.particle
            .diameter_mm
            .unwrap_or_else(|| self.gradation.mean_diameter_mm())
    }

    /// Each particle's film under `network.stiffness: two_particle`.
    pub fn films(&self) -> crate::network::Films {
        if self.film.per_particle {
            crate::network::Films::PerParticle(self.film.law)
        } else {
            crate::network::Films::Uniform
        }
    }

    /// Film thickness δ, µm: the given value, or eqn (3) for D.
    pub fn film_thickness_um(&self) -> f64 {
        self.film
            .thickness_um
            .unwrap_or_else(|| self.film.law.thickness_um(self.particle_diameter_mm()))
    }

    /// Eqn (25): matrix thickness h, mm, for the mean radius and volume fraction.
    pub fn matrix_thickness_mm(&self) -> f64 {
        crate::material::matrix::matrix_thickness(
            0.5 * self.particle_diameter_mm(),
            self.matrix.particle_volume_fraction,
        )
    }

    /// The matrix modulus history E(t) of the Marshall test in physical time:
    /// eqn (1) (form `readings.prony_form`) × `marshall.modulus_factor` with
    /// times shifted by a_T (eqn 2) at `matrix.temperature_c`, or Table 2's
    /// constant interface modulus (`marshall.modulus: table2`).
    pub fn relaxation(&self) -> crate::solver::viscoelastic::Relaxation {
        use crate::solver::viscoelastic::Relaxation;
        match self.marshall.modulus {
            crate::marshall::ModulusSource::Table2 => Relaxation {
                e_inf: self.interface.youngs_modulus_pa,
                terms: Vec::new(),
            },
            crate::marshall::ModulusSource::Prony => Relaxation::from_prony(
                &self.matrix.binder,
                self.readings.prony_form,
                self.marshall.modulus_factor,
                self.matrix.wlf.shift(self.matrix.temperature_c),
            ),
        }
    }

    /// The Marshall core's input ([`crate::marshall::simulate`]).
    pub fn marshall_input(&self) -> crate::marshall::MarshallInput {
        crate::marshall::MarshallInput {
            config: self.marshall.clone(),
            specimen_diameter_mm: self.specimen.diameter_mm,
            contact: self.contact_input(),
            network: self.network.clone(),
            relaxation: self.relaxation(),
            solver: self.solver,
            failure: self.failure.clone(),
            specimen_height_mm: self.specimen.height_mm,
            seed: self.specimen.seed,
        }
    }

    /// The two-particle model inputs in SI units.
    pub fn contact_input(&self) -> ContactInput {
        ContactInput {
            rp_m: 0.5e-3 * self.particle_diameter_mm(),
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

/// Parse one YAML text within the limits: at most [`MAX_NESTING`] levels
/// (checked on the text before the parser sees it, so a file of nested `[`
/// fails at once), no YAML tags (`!Foo` is an error, not ignored).
fn parse_text(origin: &str, text: &str) -> Result<serde_yaml::Value, ScenarioError> {
    let depth = text_nesting(text);
    if depth > MAX_NESTING {
        return Err(ScenarioError::Limit {
            origin: origin.to_owned(),
            what: format!("nests {depth} levels deep; allowed: at most {MAX_NESTING}"),
        });
    }
    let v: serde_yaml::Value = serde_yaml::from_str(text).map_err(|e| {
        let message = e.to_string();
        ScenarioError::Yaml {
            origin: origin.to_owned(),
            key: None,
            message: duplicate_words(text, &message).unwrap_or(message),
        }
    })?;
    reject_tags(&v, "").map_err(|(key, tag)| ScenarioError::Yaml {
        origin: origin.to_owned(),
        key: (!key.is_empty()).then_some(key),
        message: format!("YAML tag `{tag}` is not allowed: a scenario holds plain values"),
    })?;
    Ok(v)
}

/// The parser's duplicate-key message (`a.b: duplicate entry with key "k"
/// at line L column C`, where L is the line of the enclosing mapping's
/// first key, not of either entry) with the lines of every entry of the key.
fn duplicate_words(text: &str, message: &str) -> Option<String> {
    let (head, tail) = message.split_once("duplicate entry with key \"")?;
    let key = tail.split_once('"')?.0;
    let parent = head.trim_end().trim_end_matches(':');
    let mut parts: Vec<&str> = if parent.is_empty() {
        Vec::new()
    } else {
        parent.split('.').collect()
    };
    parts.push(key);
    let lines = duplicate_lines(text, &parts);
    // Not found as block-style entries (flow style, or another key's): the
    // parser's own message.
    let times = match lines.as_slice() {
        [] | [_] => return None,
        [a, b] => format!("twice (lines {a} and {b})"),
        [rest @ .., last] => format!(
            "{} times (lines {} and {last})",
            lines.len(),
            rest.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    Some(format!(
        "{}the key `{key}` is given {times}; give each key once",
        if parent.is_empty() {
            String::new()
        } else {
            format!("{parent}: ")
        },
    ))
}

/// The 1-based lines of the block-style key path `parts`: its first entry
/// ([`key_line`]) and every later one at the same indentation in the same block.
fn duplicate_lines(text: &str, parts: &[&str]) -> Vec<usize> {
    let Some(first) = key_line(text, parts) else {
        return Vec::new();
    };
    let key = parts.last().copied().unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    let indent = |l: &str| l.len() - l.trim_start().len();
    let entry = |l: &str| {
        l.trim_start()
            .strip_prefix(key)
            .is_some_and(|r| r.trim_start().starts_with(':'))
    };
    // Only a block-style entry (`key:` first on its line) has siblings to find.
    let Some(&head) = first
        .checked_sub(1)
        .and_then(|k| lines.get(k))
        .filter(|l| entry(l))
    else {
        return Vec::new();
    };
    let d = indent(head);
    let mut found = vec![first];
    for (i, l) in lines.iter().enumerate().skip(first) {
        let body = l.trim_start();
        if body.is_empty() || body.starts_with('#') {
            continue;
        }
        if indent(l) < d {
            break;
        }
        if indent(l) == d && entry(l) {
            found.push(i + 1);
        }
    }
    found
}

/// An upper bound of the nesting depth of a YAML text: flow brackets
/// (`[`, `{`) outside quotes and comments, plus block indentation levels.
pub fn text_nesting(text: &str) -> usize {
    let mut worst = 0;
    let mut indents: Vec<usize> = Vec::new();
    let mut flow = 0usize;
    for line in text.lines() {
        let body = line.trim_start_matches([' ', '-']);
        if flow == 0 && !body.is_empty() && !body.starts_with('#') {
            let ind = line.len() - body.len();
            while indents.last().is_some_and(|&t| t >= ind) {
                indents.pop();
            }
            indents.push(ind);
        }
        let mut quote: Option<char> = None;
        for c in line.chars() {
            match (quote, c) {
                (Some(q), c) if c == q => quote = None,
                (Some(_), _) => {}
                (None, '\'' | '"') => quote = Some(c),
                (None, '#') => break,
                (None, '[' | '{') => flow += 1,
                (None, ']' | '}') => flow = flow.saturating_sub(1),
                _ => {}
            }
            worst = worst.max(indents.len() + flow);
        }
        worst = worst.max(indents.len() + flow);
    }
    worst
}

/// The first YAML tag in `v`, as (dotted key, tag).
fn reject_tags(v: &serde_yaml::Value, at: &str) -> Result<(), (String, String)> {
    use serde_yaml::Value as V;
    match v {
        V::Tagged(t) => Err((at.to_owned(), t.tag.to_string())),
        V::Mapping(m) => {
            for (k, x) in m {
                let name = match k {
                    V::String(s) => s.clone(),
                    other => serde_yaml::to_string(other)
                        .unwrap_or_default()
                        .trim()
                        .to_owned(),
                };
                let key = if at.is_empty() {
                    name
                } else {
                    format!("{at}.{name}")
                };
                reject_tags(k, &key)?;
                reject_tags(x, &key)?;
            }
            Ok(())
        }
        V::Sequence(s) => {
            for (i, x) in s.iter().enumerate() {
                reject_tags(x, &format!("{at}[{i}]"))?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Where the value of the range error's `key` came from, in words: the
/// last `--set` that touches it, the user's file (with the key's line when
/// it can be found), or the canonical scenario; `None` when `key` is not a
/// scenario key (a derived parameter's name).
fn value_origin(
    origin: &str,
    text: &str,
    user: &serde_yaml::Value,
    sets: &[String],
    key: &str,
) -> Option<String> {
    let plain = plain_parts(key);
    if let Some(s) = set_giving(sets, &plain) {
        // The key as given (the value is in the message already).
        return Some(format!(
            "set by --set {}",
            s.split('=').next().unwrap_or(s).trim()
        ));
    }
    let canonical = origin == "built-in canonical";
    if !canonical && lookup(user, &plain) {
        return Some(format!(
            "set in {}",
            blame_origin(origin, text, user, &[], Some(key))
        ));
    }
    if lookup(
        &parse_text("built-in canonical", CANONICAL_YAML).ok()?,
        &plain,
    ) {
        return Some("the built-in canonical value".to_owned());
    }
    // The extension sections are left out of the canonical text: their
    // keys not given anywhere hold the section's default.
    matches!(plain.first(), Some(&("failure" | "its")))
        .then(|| format!("the default of the {} section", plain[0]))
}

/// A deserializer's message in the scenario's words: its Rust type names
/// ("struct FailureConfig", "a Value::Tagged enum") become what the key
/// takes (docs/scenario.md lists each key's values).
fn user_words(message: &str) -> String {
    if let Some((head, tail)) = message.split_once("expected struct ") {
        let rest = tail.split_once(' ').map_or("", |(_, r)| r);
        return format!(
            "{head}expected a mapping of keys (docs/scenario.md){}",
            if rest.is_empty() {
                String::new()
            } else {
                format!(" {rest}")
            }
        );
    }
    if message.contains("expected a Value::Tagged enum") {
        return message.replace(
            "expected a Value::Tagged enum",
            "expected one of the key's named values (docs/scenario.md)",
        );
    }
    // Rust's type names as the allowed values they stand for.
    for (rust, words) in [
        (
            "expected usize",
            "expected a whole number >= 0, written without a point or exponent (e.g. 1000, not 1e3 or 1000.0)",
        ),
        (
            "expected u64",
            "expected a whole number in [0, 2^64 - 1], written without a point or exponent",
        ),
        (
            "expected u32",
            "expected a whole number in [0, 2^32 - 1], written without a point or exponent",
        ),
        (
            "expected u16",
            "expected a whole number in [0, 65535], written without a point or exponent",
        ),
        ("expected f64", "expected a number (without quotes)"),
        (
            "expected a boolean",
            "expected true or false (without quotes)",
        ),
    ] {
        if let Some(head) = message.strip_suffix(rust) {
            return format!("{head}{words}");
        }
        if message.contains(&format!("{rust} ")) {
            return message.replacen(rust, words, 1);
        }
    }
    message.to_owned()
}

/// The last `--set` that gives the key path `plain`: the key itself, a key
/// below it, or a parent: a mapping that holds it, or anything else (which
/// replaced the whole subtree).
fn set_giving<'s>(sets: &'s [String], plain: &[&str]) -> Option<&'s String> {
    sets.iter().rev().find(|s| {
        let (k, v) = s.split_once('=').unwrap_or((s.as_str(), ""));
        let k = plain_parts(k.trim());
        let n = k.len().min(plain.len());
        k[..n] == plain[..n]
            && (k.len() >= plain.len()
                || match serde_yaml::from_str::<serde_yaml::Value>(v) {
                    Ok(value @ serde_yaml::Value::Mapping(_)) => lookup(&value, &plain[k.len()..]),
                    _ => true,
                })
    })
}

/// The parts of a dotted key without their `[i]` indices.
fn plain_parts(key: &str) -> Vec<&str> {
    key.split('.')
        .map(|p| p.split('[').next().unwrap_or(p))
        .collect()
}

/// Whether the key path `plain` is in `value`.
fn lookup(value: &serde_yaml::Value, plain: &[&str]) -> bool {
    let mut cur = value;
    for p in plain {
        match cur.get(*p) {
            Some(v) => cur = v,
            None => return false,
        }
    }
    true
}

/// Where the value at `key` came from: the last `--set` that touches it, the
/// user's file (with the line of the key when it can be found), or the
/// built-in canonical scenario.
fn blame_origin(
    origin: &str,
    text: &str,
    user: &serde_yaml::Value,
    sets: &[String],
    key: Option<&str>,
) -> String {
    let Some(key) = key else {
        return origin.to_owned();
    };
    let plain = plain_parts(key);
    if let Some(s) = set_giving(sets, &plain) {
        return format!("--set {s}");
    }
    if !lookup(user, &plain) {
        return origin.to_owned();
    }
    match key_line(text, &plain) {
        Some(line) => format!("{origin} line {line}"),
        None => origin.to_owned(),
    }
}

/// The 1-based line of the block-style key path `parts` in `text` (each part
/// found after the previous one, at a deeper indentation), if it is there.
fn key_line(text: &str, parts: &[&str]) -> Option<usize> {
    let mut from = 0;
    let mut indent: Option<usize> = None;
    // Each line without its comment (a line that is all comment is blank;
    // a ` #` inside a quoted value is rare in a scenario).
    let lines: Vec<&str> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with('#') {
                ""
            } else {
                l.find(" #").map_or(l, |k| &l[..k])
            }
        })
        .collect();
    let mut found: Option<usize> = None;
    // What follows the previous part on its line (flow style: `a: {b: 1}`).
    let mut rest = "";
    for p in parts {
        if found.is_some() {
            let at = [format!("{{{p}:"), format!(" {p}:")]
                .iter()
                .filter_map(|pat| rest.find(pat.as_str()).map(|k| k + pat.len()))
                .min();
            if let Some(k) = at {
                rest = &rest[k..];
                continue;
            }
        }
        found = None;
        for (i, l) in lines.iter().enumerate().skip(from) {
            let body = l.trim_start();
            let ind = l.len() - body.len();
            if indent.is_some_and(|d| ind <= d) && !body.is_empty() && !body.starts_with('#') {
                // Left the parent's block.
                if i > from {
                    break;
                }
            }
            let at = [format!("{p}:"), format!("{{{p}:"), format!(" {p}:")]
                .iter()
                .enumerate()
                .filter_map(|(n, pat)| match n {
                    0 => body.starts_with(pat.as_str()).then_some(pat.len()),
                    _ => body.find(pat.as_str()).map(|k| k + pat.len()),
                })
                .min();
            if let Some(k) = at {
                found = Some(i);
                from = i + 1;
                indent = Some(ind);
                rest = &body[k..];
                break;
            }
        }
        found?;
    }
    found.map(|i| i + 1)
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
    if val.trim().is_empty() {
        return Err(err(
            "empty value (write `null` for a key that takes none, e.g. film.thickness_um=null)",
        ));
    }
    if text_nesting(val) > MAX_NESTING {
        return Err(err(&format!(
            "value nests deeper than {MAX_NESTING} levels"
        )));
    }
    let value: serde_yaml::Value =
        serde_yaml::from_str(val).map_err(|e| err(&format!("value is not valid YAML: {e}")))?;
    if let Err((_, tag)) = reject_tags(&value, "") {
        return Err(err(&format!(
            "YAML tag `{tag}` is not allowed: a scenario holds plain values"
        )));
    }
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur = root;
    for (i, part) in parts.iter().enumerate() {
        // `name[k]` addresses item k of a sequence (e.g. matrix.binder.terms[0].alpha).
        let (name, index) = match part.split_once('[') {
            Some((n, rest)) => {
                let k = rest
                    .strip_suffix(']')
                    .and_then(|k| k.parse::<usize>().ok())
                    .ok_or_else(|| {
                        err(&format!(
                            "`{part}`: an index is written name[k], k = 0, 1, …"
                        ))
                    })?;
                (n, Some(k))
            }
            None => (*part, None),
        };
        let map = cur
            .as_mapping_mut()
            .ok_or_else(|| err(&format!("`{}` is not a section", parts[..i].join("."))))?;
        let k = serde_yaml::Value::String(name.to_owned());
        let last = i + 1 == parts.len();
        if let Some(idx) = index {
            let seq = map
                .get_mut(&k)
                .and_then(serde_yaml::Value::as_sequence_mut)
                .ok_or_else(|| err(&format!("`{name}` is not a list")))?;
            let len = seq.len();
            let item = seq.get_mut(idx).ok_or_else(|| {
                err(&format!(
                    "`{part}`: the list has {len} items (indices 0 to {})",
                    len.saturating_sub(1)
                ))
            })?;
            if last {
                if item.is_mapping() && value.is_mapping() {
                    merge(item, value);
                } else {
                    *item = value;
                }
                return Ok(());
            }
            cur = item;
            continue;
        }
        if last {
            match map.get_mut(&k) {
                // A mapping merges key by key, as a file section does.
                Some(slot) if slot.is_mapping() && value.is_mapping() => merge(slot, value),
                _ => {
                    map.insert(k, value);
                }
            }
            return Ok(());
        }
        if !map.contains_key(&k) {
            map.insert(k.clone(), serde_yaml::Value::Mapping(Default::default()));
        }
        cur = map.get_mut(&k).expect("inserted above");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{key_line, text_nesting};

    #[test]
    fn nesting_counts_flow_brackets_and_block_indentation() {
        assert_eq!(text_nesting("a: 1\n"), 1);
        assert_eq!(text_nesting("a:\n  b:\n    c: [1, [2]]\n"), 5);
        // Brackets inside quotes and comments do not count.
        assert_eq!(text_nesting("a: \"[[[[\" # [[[[\n"), 1);
        assert!(text_nesting(&"[".repeat(100)) > 32);
    }

    #[test]
    fn a_duplicate_key_names_the_lines_of_its_entries() {
        let text = "name: x\nspecimen:\n  seed: 3\n  particles: 300\n  # particles: 5\n  particles: 400\nname: y\n";
        let e = super::Scenario::from_yaml("dup.yaml", text, &[])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("the key `particles` is given twice (lines 4 and 6)"),
            "{e}"
        );
        assert!(e.contains("specimen: "), "{e}");
        let e = super::Scenario::from_yaml("dup.yaml", "name: x\nname: y\nname: z\n", &[])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("the key `name` is given 3 times (lines 1, 2 and 3)"),
            "{e}"
        );
        // Flow style, or a later key of the same name elsewhere: the parser's
        // own message (it names a line), never a wrong pair of lines.
        let e =
            super::Scenario::from_yaml("dup.yaml", "specimen: {seed: 1, seed: 2}\nseed: 3\n", &[])
                .unwrap_err()
                .to_string();
        assert!(e.contains("duplicate entry with key"), "{e}");
        let text = "specimen:\n  seed: 1\n  seed: 2\nmarshall:\n  seed: 3\n";
        let e = super::Scenario::from_yaml("dup.yaml", text, &[])
            .unwrap_err()
            .to_string();
        assert!(e.contains("is given twice (lines 2 and 3)"), "{e}");
    }

    #[test]
    fn key_line_finds_block_keys_in_order() {
        let t = "name: x\n# c\nparticle:\n  poisson_ratio: 0.2\n  youngs_modulus_pa: abc\nfilm:\n  youngs_modulus_pa: 1\n";
        assert_eq!(key_line(t, &["particle", "youngs_modulus_pa"]), Some(5));
        assert_eq!(key_line(t, &["film", "youngs_modulus_pa"]), Some(7));
        assert_eq!(key_line(t, &["matrix"]), None);
    }
}
