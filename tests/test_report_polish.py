

def test_a_probe_recording_is_inlined_as_webp_and_a_disguised_file_is_not(tmp_path):
    from PIL import Image
    from test_report import _run

    from probeplan.report import write_reports

    run = _run(tmp_path)
    probed = next(o for o in run["objects"] if o["source"] == "probed")
    anim = tmp_path / "probes" / probed["name"] / "animation_side.webp"
    frames = [Image.new("RGB", (32, 24), (40 * k, 0, 0)) for k in range(3)]
    frames[0].save(anim, format="WEBP", save_all=True, append_images=frames[1:], duration=100)
    fake = tmp_path / "probes" / probed["name"] / "sensing.png"
    fake.write_text("<svg onload=alert(1)>")                           # not an image at all
    probed["evidence"]["media"] = {"animation_side": str(anim), "sensing_plot": str(fake)}
    html = write_reports(run, tmp_path)["report_html"].read_text()
    srcs = re.findall(r'src="([^"]*)"', html)
    assert sum(s.startswith("data:image/webp;base64,") for s in srcs) == 1
    assert "onload" not in html.replace("&lt;svg onload", "")
    assert "not a PNG or WebP file" in html
