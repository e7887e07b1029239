//! The `modrc` command line.

fn main() {}
