//! Amplitude spectra and peak detection (work in progress).
