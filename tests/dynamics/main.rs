//! Dynamics: the paper's three examples against bar theory, Coulomb's law
//! and the energy balance; free flight, loads, the pair filter, the
//! factorizations, invalid problems and failed steps.

mod factorization;
mod filter;
mod free_flight;
mod invalid;
mod loads;
mod plate;
mod results;
mod rods;
mod round;
