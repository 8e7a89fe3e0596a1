//! The accuracy study of inclino: how far each numeric type is from f64, and how far the
//! method is from the truth, on real recordings. The binary `inclino-study` drives it; the
//! library part exists so the tests can reach the parsing and the metrics.

pub mod cli;
pub mod configs;
pub mod cost;
pub mod data;
pub mod metrics;
pub mod model;
pub mod output;
pub mod peers;
pub mod plot;
pub mod report;
pub mod study;
pub mod units;
