//! # asphalt-dem
//!
//! A verification-focused reference implementation of the discrete element
//! model of asphalt concrete and its virtual Marshall test by Rimša,
//! Kačianauskas & Sivilevičius (2014), J. Civil Eng. Manag. 20(4):570–580.
//!
//! The modules follow the paper's forward sequence (§3):
//! [`scenario`] → [`material`] → [`contact`] → (specimen → network → solver →
//! marshall), with [`calibrate`] fitting the unstated inputs of Table 2 and
//! [`verification`] holding the paper-claim cases. docs/model.md maps every
//! equation to its function and test.
//!
//! ```
//! use asphalt_dem::{contact::element_stiffness, scenario::Scenario};
//!
//! // Table 2, delta = 50 um: k_total = 7.59e4 N/m to three significant figures.
//! let sc = Scenario::load(None, &["film.thickness_um=50".to_string()]).unwrap();
//! let k = element_stiffness(&sc.contact_input()).unwrap().k_total;
//! assert_eq!(format!("{k:.2e}"), "7.59e4");
//! ```

// Index loops mirror the equations (i, j, axis) and stay as written.
#![allow(clippy::needless_range_loop)]

pub mod budget;
pub mod calibrate;
pub mod contact;
pub mod crosscheck;
pub mod decks;
pub mod failure;
pub mod io;
pub mod its;
pub mod marshall;
pub mod material;
pub mod network;
pub mod numfmt;
pub mod pipeline;
pub mod progress;
pub mod report;
pub mod scenario;
pub mod solver;
pub mod specimen;
pub mod sweep;
pub mod verification;
