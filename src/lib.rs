pub use stokes_complex as complex;
