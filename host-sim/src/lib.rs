//! modrc-sim: a fast, deterministic 2D e-puck world (the stand-in for Webots).
