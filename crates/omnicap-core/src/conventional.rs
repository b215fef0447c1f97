//! Conventional capturability analysis (paper Sec. VI-B, Koolen et al.; model.md section 8).
