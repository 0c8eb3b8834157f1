//! Leg numbering and observed leg sets.
//!
//! Legs are numbered 1..=6 to the user and 0..=5 inside the crate. A [`LegSet`] is an ordered set
//! of 3 to 6 distinct legs; the order is the order in which the user gives the matching leg
//! directions. A [`LegTriple`] is a leg set of exactly three legs, the observed legs of a hidden
//! 3-UPS robot.

use crate::error::{Result, SolverError};
use std::fmt;

/// Number of legs of a Gough-Stewart platform.
pub const LEG_COUNT: usize = 6;

/// An ordered set of 3 to 6 distinct legs (0-based indices inside).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct LegSet {
    legs: Vec<usize>,
}

impl LegSet {
    /// Builds a leg set from 1-based leg numbers, refusing unknown or repeated legs and sizes
    /// outside 3..=6.
    pub fn from_one_based(numbers: &[i64]) -> Result<Self> {
        if numbers.len() < 3 || numbers.len() > LEG_COUNT {
            return Err(SolverError::InvalidLegs(format!(
                "expected 3 to 6 legs, got {}",
                numbers.len()
            )));
        }
        let mut legs = Vec::with_capacity(numbers.len());
        for &n in numbers {
            if !(1..=LEG_COUNT as i64).contains(&n) {
                return Err(SolverError::InvalidLegs(format!(
                    "unknown leg {n} (legs are numbered 1 to 6)"
                )));
            }
            let idx = (n - 1) as usize;
            if legs.contains(&idx) {
                return Err(SolverError::InvalidLegs(format!("leg {n} is repeated")));
            }
            legs.push(idx);
        }
        Ok(Self { legs })
    }

    /// Parses a comma-separated list of 1-based leg numbers such as `1,2,4`.
    ///
    /// ```
    /// use legsight_solver::LegSet;
    /// let s = LegSet::parse("1,2,4").unwrap();
    /// assert_eq!(s.indices(), &[0, 1, 3]);
    /// assert!(LegSet::parse("1,2,2").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self> {
        let mut numbers = Vec::new();
        for part in text.split(',') {
            let part = part.trim();
            let n: i64 = part.parse().map_err(|_| {
                SolverError::InvalidLegs(format!("'{part}' is not a leg number in '{text}'"))
            })?;
            numbers.push(n);
        }
        Self::from_one_based(&numbers)
    }

    /// All six legs in order.
    pub fn all() -> Self {
        Self {
            legs: (0..LEG_COUNT).collect(),
        }
    }

    /// The 0-based leg indices, in the user's order.
    pub fn indices(&self) -> &[usize] {
        &self.legs
    }

    /// The 1-based leg numbers, in the user's order.
    pub fn one_based(&self) -> Vec<usize> {
        self.legs.iter().map(|l| l + 1).collect()
    }

    /// Number of legs in the set.
    pub fn len(&self) -> usize {
        self.legs.len()
    }

    /// Always false: a leg set has at least three legs.
    pub fn is_empty(&self) -> bool {
        self.legs.is_empty()
    }

    /// The triple, when the set has exactly three legs.
    pub fn as_triple(&self) -> Option<LegTriple> {
        (self.legs.len() == 3).then(|| LegTriple([self.legs[0], self.legs[1], self.legs[2]]))
    }

    /// Every leg set of `size` legs out of six, in lexicographic order of sorted indices
    /// (20 triples, 15 quadruples, 6 quintuples, 1 sextuple).
    pub fn all_of_size(size: usize) -> Result<Vec<Self>> {
        if !(3..=LEG_COUNT).contains(&size) {
            return Err(SolverError::InvalidLegs(format!(
                "leg set size must be 3 to 6, got {size}"
            )));
        }
        let mut out = Vec::new();
        for mask in 0u32..(1 << LEG_COUNT) {
            if mask.count_ones() as usize == size {
                let legs: Vec<usize> = (0..LEG_COUNT).filter(|i| mask & (1 << i) != 0).collect();
                out.push(Self { legs });
            }
        }
        out.sort();
        Ok(out)
    }
}

impl PartialOrd for LegSet {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for LegSet {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.legs.cmp(&other.legs)
    }
}

impl fmt::Display for LegSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.one_based().iter().map(|n| n.to_string()).collect();
        write!(f, "{{{}}}", parts.join(","))
    }
}

/// Three distinct observed legs (0-based), the legs of a hidden 3-UPS robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LegTriple(pub [usize; 3]);

impl LegTriple {
    /// Builds a triple from 1-based leg numbers.
    ///
    /// ```
    /// use legsight_solver::LegTriple;
    /// assert_eq!(LegTriple::from_one_based([1, 2, 4]).unwrap().0, [0, 1, 3]);
    /// assert!(LegTriple::from_one_based([1, 7, 4]).is_err());
    /// ```
    pub fn from_one_based(numbers: [i64; 3]) -> Result<Self> {
        let set = LegSet::from_one_based(&numbers)?;
        Ok(set.as_triple().expect("three legs"))
    }

    /// Parses `i,j,k` (1-based).
    pub fn parse(text: &str) -> Result<Self> {
        let set = LegSet::parse(text)?;
        set.as_triple().ok_or_else(|| {
            SolverError::InvalidLegs(format!(
                "expected exactly 3 legs for a hidden 3-UPS robot, got {}",
                set.len()
            ))
        })
    }

    /// The 1-based leg numbers.
    pub fn one_based(&self) -> [usize; 3] {
        [self.0[0] + 1, self.0[1] + 1, self.0[2] + 1]
    }

    /// As a leg set.
    pub fn to_set(self) -> LegSet {
        LegSet {
            legs: self.0.to_vec(),
        }
    }
}

/// Parses observed leg directions `ux,uy,uz;ux,uy,uz;...` (the `--directions` argument of the
/// CLI). Only the syntax is checked here: the count and the unit norms are validated later, with
/// the legs they belong to.
///
/// ```
/// use legsight_solver::legs::parse_directions;
/// let d = parse_directions("0,0,1; 1,0,0").unwrap();
/// assert_eq!(d.len(), 2);
/// assert_eq!(d[1].x, 1.0);
/// assert!(parse_directions("0,0").is_err());
/// assert!(parse_directions("0,0,x").is_err());
/// ```
pub fn parse_directions(text: &str) -> Result<Vec<nalgebra::Vector3<f64>>> {
    text.split(';')
        .map(|part| {
            let v: Vec<f64> = part
                .split(',')
                .map(|s| {
                    s.trim().parse::<f64>().map_err(|_| {
                        SolverError::InvalidDirection(format!(
                            "'{}' is not a number in directions '{text}'",
                            s.trim()
                        ))
                    })
                })
                .collect::<Result<_>>()?;
            if v.len() != 3 {
                return Err(SolverError::InvalidDirection(format!(
                    "a direction needs 3 components, got {} in '{part}'",
                    v.len()
                )));
            }
            Ok(nalgebra::Vector3::new(v[0], v[1], v[2]))
        })
        .collect()
}

impl fmt::Display for LegTriple {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.to_set().fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_refuses() {
        assert_eq!(
            LegSet::parse(" 2, 3 ,6").unwrap().one_based(),
            vec![2, 3, 6]
        );
        assert!(LegSet::parse("1,2").is_err());
        assert!(LegSet::parse("0,1,2").is_err());
        assert!(LegSet::parse("1,2,x").is_err());
        assert!(LegSet::parse("1,2,3,4,5,6,1").is_err());
        assert!(LegTriple::parse("1,2,3,4").is_err());
    }

    #[test]
    fn combinations_count() {
        let counts: Vec<usize> = (3..=6)
            .map(|k| LegSet::all_of_size(k).unwrap().len())
            .collect();
        assert_eq!(counts, vec![20, 15, 6, 1]);
        assert!(LegSet::all_of_size(2).is_err());
    }
}
