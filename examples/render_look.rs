// Quick look at a rendered frame (PNG or TIFF): writes an 8-bit preview next to it.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = std::path::Path::new(&args[1]);
    let gain: f64 = args.get(2).and_then(|g| g.parse().ok()).unwrap_or(1.0);
    let frame = glare::imaging::read_frame(path).unwrap();
    let (w, h) = (frame.width(), frame.height());
    let gain = gain * 65535.0 / f64::from(frame.max_count());
    let img = glare::render::preview::rgb8(w, h, frame.data(), gain).unwrap();
    let cx: f64 = args
        .get(3)
        .and_then(|g| g.parse().ok())
        .unwrap_or(w as f64 / 2.0);
    let cy: f64 = args
        .get(4)
        .and_then(|g| g.parse().ok())
        .unwrap_or(h as f64 / 2.0);
    let crop = glare::render::preview::crop_zoom(&img, cx, cy, 128, 3);
    crop.save(path.with_extension("look.png")).unwrap();
}
