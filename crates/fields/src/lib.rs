//! # stokes-fields
//!
//! Metrics that change and the fields that live on them: discrete surface Ricci flow to
//! prescribed cone curvature with its flat layout, the Levi-Civita connection, parallel
//! transport and holonomy, and direction and cross fields with prescribed or automatically
//! placed singularities.
