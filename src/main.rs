//! `legsight`: command-line front end of the legsight toolkit.

fn main() {
    println!("legsight");
}
