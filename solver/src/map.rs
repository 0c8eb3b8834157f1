//! Accuracy maps (in progress).
