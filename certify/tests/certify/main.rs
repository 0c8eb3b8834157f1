//! Integration tests of legsight-certify, one binary: interval enclosures against exact
//! error-free transforms ([`enclosure`]), mid-rad dot products against exact integers
//! ([`midrad`]), and Krawczyk certification on systems with known zeros ([`krawczyk`]).

mod enclosure;
mod krawczyk;
mod midrad;
