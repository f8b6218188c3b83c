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

pub mod calibrate;
pub mod contact;
pub mod io;
pub mod material;
pub mod scenario;
pub mod sweep;
pub mod verification;
