//! Placeholder: spectra are being written.
