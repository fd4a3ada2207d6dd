//! Wrap modes: what a texture is outside [0, 1].
//!
//! RenderMan's `MakeTexture` names one per direction: "periodic" repeats the image,
//! "clamp" extends its edge pixels, "black" is zero outside. They matter both when the MIP
//! levels are filtered (a periodic map's edge pixels average with the opposite edge) and
//! at lookup, so both use [`Wrap::index`].

use std::fmt;

/// How texel indices outside the image are resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Wrap {
    #[default]
    Periodic,
    Clamp,
    Black,
}

impl Wrap {
    /// The mode a RIB string names ("periodic", "clamp", "black"); `None` for others.
    pub fn parse(name: &str) -> Option<Wrap> {
        match name {
            "periodic" => Some(Wrap::Periodic),
            "clamp" => Some(Wrap::Clamp),
            "black" => Some(Wrap::Black),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Wrap::Periodic => "periodic",
            Wrap::Clamp => "clamp",
            Wrap::Black => "black",
        }
    }

    /// The texel that index `i` of a row of `n` reads, or `None` where the texture is black.
    pub fn index(self, i: i64, n: usize) -> Option<usize> {
        let n = n as i64;
        if (0..n).contains(&i) {
            return Some(i as usize); // inside: the common case, without a division
        }
        match self {
            Wrap::Periodic => Some(i.rem_euclid(n) as usize),
            Wrap::Clamp => Some(i.clamp(0, n - 1) as usize),
            Wrap::Black => (0..n).contains(&i).then_some(i as usize),
        }
    }
}

impl fmt::Display for Wrap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_at_the_edges() {
        assert_eq!(Wrap::Periodic.index(-1, 4), Some(3));
        assert_eq!(Wrap::Periodic.index(9, 4), Some(1));
        assert_eq!(Wrap::Clamp.index(-5, 4), Some(0));
        assert_eq!(Wrap::Clamp.index(7, 4), Some(3));
        assert_eq!(Wrap::Black.index(-1, 4), None);
        assert_eq!(Wrap::Black.index(4, 4), None);
        assert_eq!(Wrap::Black.index(3, 4), Some(3));
    }

    #[test]
    fn names_round_trip() {
        for w in [Wrap::Periodic, Wrap::Clamp, Wrap::Black] {
            assert_eq!(Wrap::parse(w.name()), Some(w));
        }
        assert_eq!(Wrap::parse("mirror"), None);
    }
}
