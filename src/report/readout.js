// The value under the pointer: every cell of a contour chart carries its design and value as an
// SVG <title>; this shows the title of the cell under the pointer in the chart's readout line.
document.querySelectorAll("figure.contour").forEach(function (figure) {
  var out = figure.querySelector("output.readout");
  if (!out) {
    return;
  }
  var show = function (event) {
    var cell = event.target.closest ? event.target.closest("rect.cell") : null;
    var title = cell ? cell.querySelector("title") : null;
    if (title) {
      out.textContent = title.textContent;
    }
  };
  figure.addEventListener("pointermove", show);
  figure.addEventListener("pointerdown", show);
});
