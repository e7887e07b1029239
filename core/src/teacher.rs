//! §IV teacher controllers: Braitenberg obstacle avoidance and red-target goal seeking.
