//! Lockstep stepping of several robots through one pass over the weights (matrix × several states).
