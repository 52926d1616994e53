//! wec-bem (under construction)
