//! # texture — texture maps for stipple
//!
//! (Being built: image readers, MIP maps, filtered lookups, environment maps, MakeTexture.)
