//! A tour as CSV, in two files: the **recorded tour** ([`recorded_tour_text`]: the readings of
//! every stop with its odometry, the file `placelearn learn` reads, its `place` column the true
//! place) and the **truth table** ([`tour_csv`]), one row per stop: `stop,place,x_m,y_m,heading_deg,path_m,odometry_dx_m,
//! odometry_dy_m`. `place`, `x_m`, `y_m` and `heading_deg` are the hidden truth (the true place
//! and the pose of the first scan), `path_m` the collision-free path length from the previous
//! stop, and the odometry the displacement measured under the drift (0 for the first stop).

use crate::files::readings_csv::ReadingRow;
use crate::files::recorded_tour::recorded_tour_csv;
use crate::settings::checked::SimulationSettings;
use crate::settings::tour::TourSettings;
use crate::simulate::tour::Tour;
use placelearn_sim::Environment;

/// The readings of `tour` as rows of a readings file: case `i` is stop `i`, labelled with its
/// true place; scan ids count the ring scans of the whole tour.
pub fn tour_reading_rows(
    env: &Environment,
    settings: &SimulationSettings,
    tour: &Tour,
) -> Vec<ReadingRow> {
    let sonars = settings.robot().sonar_count;
    let mut rows = Vec::new();
    let mut scan_id = 0u64;
    for (i, (stop, readings)) in tour
        .stops
        .iter()
        .zip(tour.readings(env, settings))
        .enumerate()
    {
        let place = &env.places()[stop.place].name;
        for (pose, scan) in stop
            .plan
            .poses(settings)
            .into_iter()
            .zip(readings.chunks(sonars))
        {
            rows.extend(scan.iter().enumerate().map(|(sensor, r)| ReadingRow {
                case_id: i as u64,
                scan_id,
                pose,
                sensor,
                range_m: r.range_m,
                place: Some(place.clone()),
            }));
            scan_id += 1;
        }
    }
    rows
}

/// The recorded tour of `tour` (docs/recorded-tour.md): its readings
/// ([`tour_reading_rows`]) and each stop's odometry under the drift of `drift`.
pub fn recorded_tour_text(
    env: &Environment,
    settings: &SimulationSettings,
    tour: &Tour,
    drift: &TourSettings,
) -> String {
    recorded_tour_csv(
        &tour_reading_rows(env, settings, tour),
        &tour.odometry(drift),
    )
}

/// The tour's truth table as CSV text (see the module).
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
