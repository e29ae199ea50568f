//! Studies: the plan (which runs), running it (in-process, any thread count, same results),
//! and what is made of the runs — convergence tables per refinement path, speed against
//! error, plots — written as markdown, CSV and SVG.

pub mod case_section;
pub mod convergence_tables;
pub mod lammps_cross_check;
pub mod leaderboard;
pub mod plots;
pub mod stability;
pub mod study_plan;
pub mod work_precision_tables;
