//! wec-freq (under construction)
