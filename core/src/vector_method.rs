//! §V baseline: Arkin's vector method with equal gains — the average of two behaviours' wheel speeds.
