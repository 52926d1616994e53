//! WEC-Sim BEMIO `.h5` files: reader and writer.
