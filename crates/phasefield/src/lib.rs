//! Placeholder: the Ambrosio–Tortorelli model is being written.
