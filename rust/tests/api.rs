//! The crate's public behaviour as a Rust caller sees it, one module per module of the
//! crate: what these tests use is only what `bogie_rs` exports. The unit tests beside the
//! code are those that need private items. One test binary, so that the crate is linked
//! once for all of them.

mod common;

mod classical;
mod contact;
mod critical_speeds;
mod dual;
mod eigen;
mod hopf;
mod hunting;
mod integrate;
mod model;
mod nonlinear;
mod params;
mod roots;
mod sensitivity;
mod simulation;
mod sweeps;
