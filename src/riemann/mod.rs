//! TEMPORARY stand-in until the Riemann module lands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RiemannFailure {
    NonPhysicalInput,
}
impl std::fmt::Display for RiemannFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self:?}")
    }
}
