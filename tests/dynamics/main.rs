//! Dynamics: the paper's three examples against bar theory, Coulomb's law
//! and the energy balance; free flight, loads, the pair filter, the
//! factorizations, invalid problems (and the checks of contact requests)
//! and failed steps; Rayleigh damping.

mod body_loads;
mod curved_contact;
mod damping;
mod defaults;
mod factorization;
mod failed_steps;
mod filter;
mod free_flight;
mod hertz;
mod hertz_arc;
mod impact_laws;
mod initial_adjustment;
mod invalid;
mod inversion;
mod loads;
mod motion;
mod patch_contact;
mod plate;
mod pressed_block;
mod quadratic_patch;
mod quickstart;
mod restore;
mod results;
mod rods;
mod round;
mod static_only;
mod statics;
mod statics_pairs;
mod statics_repeat;
mod surface_mistakes;
mod surfaces;
#[path = "../support/two_blocks.rs"]
mod two_blocks;
mod validation;
