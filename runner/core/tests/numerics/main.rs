//! The integration tests of `runner-core`, one binary: each module was one test
//! binary before, with the shared support modules declared once here.

mod frf_support;
mod iterate_support;
mod mimo_support;

mod bic_degree;
mod bouc_wen_sysid;
mod bouc_wen_transformed;
mod broyden_update;
mod divergence_guard;
mod fewer_runs;
mod fig3_experiment;
mod frf_coherence_weighting;
mod frf_errors;
mod frf_linear;
mod frf_noise;
mod frf_nonlinear;
mod frf_sanathanan_koerner;
mod iterate_conventional;
mod iterate_linear;
mod mimo_longrecord;
mod mimo_quarter_car;
mod mimo_quarter_car_transformed;
mod mimo_two_actuator;
