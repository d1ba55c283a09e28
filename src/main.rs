//! Command-line front end of asv-fixed-time.
fn main() {}
