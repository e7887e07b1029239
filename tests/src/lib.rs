//! modrc-tests: workspace-level end-to-end tests live in `tests/`.
