//! wec-time (under construction)
