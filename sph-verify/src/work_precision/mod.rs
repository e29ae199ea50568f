//! Speed against error: one record per run (scheme × resolution), the Pareto front of wall
//! time against error, the time a scheme needs to reach a target error, and a table that
//! lists failed runs with their reason instead of dropping them.

mod pareto_front;
mod run_record;
mod time_to_reach;
mod work_precision_table;

pub use pareto_front::pareto_front;
pub use run_record::RunRecord;
pub use time_to_reach::time_to_reach;
pub use work_precision_table::to_table;
