//! The fast exact tension solvers (`core::tension::fast`) against clarabel and on hard cases.

#[path = "fast_cases.rs"]
mod cases;
#[path = "fast_differential.rs"]
mod differential;
#[path = "fast_properties.rs"]
mod properties;
#[path = "fast_smooth.rs"]
mod smooth;
