//! Signal processing for the rigs: spectra, peaks, band-pass filters, orbits.
