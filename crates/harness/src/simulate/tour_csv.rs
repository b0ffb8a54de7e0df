//! A tour as CSV, one row per stop: `stop,place,x_m,y_m,heading_deg,path_m,odometry_dx_m,
//! odometry_dy_m`. `place`, `x_m`, `y_m` and `heading_deg` are the hidden truth (the true place
//! and the pose of the first scan), `path_m` the collision-free path length from the previous
//! stop, and the odometry the displacement measured under the drift (0 for the first stop).

use crate::settings::tour::TourSettings;
use crate::simulate::tour::Tour;
use placelearn_sim::Environment;

/// The tour's CSV text.
pub fn tour_csv(env: &Environment, tour: &Tour, drift: &TourSettings) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "stop",
        "place",
        "x_m",
        "y_m",
        "heading_deg",
        "path_m",
        "odometry_dx_m",
        "odometry_dy_m",
    ])
    .expect("writing to memory");
    for (i, (stop, (dx, dy))) in tour.stops.iter().zip(tour.odometry(drift)).enumerate() {
        let p = stop.position();
        w.write_record([
            i.to_string(),
            env.places()[stop.place].name.clone(),
            p.x.to_string(),
            p.y.to_string(),
            stop.plan.heading_rad.to_degrees().to_string(),
            stop.path_m.to_string(),
            dx.to_string(),
            dy.to_string(),
        ])
        .expect("writing to memory");
    }
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8")
}
