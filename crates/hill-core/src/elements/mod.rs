//! The four elements of the MTC (paper section 2, Fig. 1), one file each, every
//! function a closed-form force of the element's length or velocity:
//! `force_length` (CE isometric force, Eq. 2), `force_velocity` (CE concentric Eq. 3–7
//! and eccentric Eq. 8–11 hyperbolas), `parallel_elastic` (PEE, Eq. 12),
//! `serial_damping` (SDE, Eq. 13) and `serial_elastic` (SEE, Eq. 14). They are
//! combined by the contraction dynamics (`crate::contraction`, Eq. 16–19).

pub mod force_length;
pub mod force_velocity;
pub mod parallel_elastic;
pub mod serial_damping;
pub mod serial_elastic;
