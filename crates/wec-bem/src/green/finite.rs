//! Finite depth (todo)
/// placeholder
pub struct FiniteDepthGreen;
