//! §III camera preprocessing: a 4×120 RGB crop → eight 4×15 blocks → mean RGB → red threshold → 1×8.
