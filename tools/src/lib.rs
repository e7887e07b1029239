//! modrc-tools: the library behind the `modrc` command line.
