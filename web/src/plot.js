// The clearance plot beside the 3-D view: the least signed distance of each
// pair class (m) against time (s), with a cursor at the timeline's time. A
// click on the plot moves the timeline there.

const kMarginLeft = 48;
const kMarginBottom = 26;
const kMarginTop = 10;
const kMarginRight = 10;
/** The plot's y range stops here (m): far pairs would flatten the near ones. */
const kMaxPlottedClearance = 1.0;

export class ClearancePlot {
  constructor(canvas, plot, colors, onSeek) {
    this.canvas = canvas;
    this.plot = plot;
    this.colors = colors;
    this.cursor = null;
    const t = plot.t;
    this.t0 = t[0];
    this.t1 = t[t.length - 1] > t[0] ? t[t.length - 1] : t[0] + 1;
    let lo = 0;
    let hi = 0;
    for (const values of Object.values(plot.series)) {
      for (const v of values) {
        if (v === null) continue;
        lo = Math.min(lo, v);
        hi = Math.max(hi, Math.min(v, kMaxPlottedClearance));
      }
    }
    this.lo = lo;
    this.hi = hi > lo ? hi : lo + 0.1;
    canvas.addEventListener('click', (event) => {
      const rect = canvas.getBoundingClientRect();
      const x = ((event.clientX - rect.left) / rect.width) * canvas.width;
      const s = (x - kMarginLeft) / (canvas.width - kMarginLeft - kMarginRight);
      onSeek(this.t0 + Math.min(1, Math.max(0, s)) * (this.t1 - this.t0));
    });
  }

  x(t) {
    return kMarginLeft + ((t - this.t0) / (this.t1 - this.t0)) * (this.canvas.width - kMarginLeft - kMarginRight);
  }

  y(v) {
    const h = this.canvas.height - kMarginTop - kMarginBottom;
    return kMarginTop + (1 - (Math.min(v, kMaxPlottedClearance) - this.lo) / (this.hi - this.lo)) * h;
  }

  draw(cursorT) {
    const c = this.canvas;
    const g = c.getContext('2d');
    g.clearRect(0, 0, c.width, c.height);
    g.fillStyle = '#fff';
    g.fillRect(0, 0, c.width, c.height);
    g.strokeStyle = '#999';
    g.lineWidth = 1;
    g.strokeRect(kMarginLeft, kMarginTop, c.width - kMarginLeft - kMarginRight, c.height - kMarginTop - kMarginBottom);
    g.fillStyle = '#333';
    g.font = '11px sans-serif';
    g.textAlign = 'right';
    for (const v of [this.lo, 0, this.hi]) {
      g.fillText(`${v.toFixed(2)} m`, kMarginLeft - 4, this.y(v) + 4);
    }
    g.textAlign = 'center';
    g.fillText(`${this.t0.toFixed(1)} s`, this.x(this.t0) + 12, c.height - 8);
    g.fillText(`${this.t1.toFixed(1)} s`, this.x(this.t1) - 12, c.height - 8);
    if (this.lo < 0) {
      g.strokeStyle = '#d00';
      g.beginPath();
      g.moveTo(this.x(this.t0), this.y(0));
      g.lineTo(this.x(this.t1), this.y(0));
      g.stroke();
    }
    for (const [name, values] of Object.entries(this.plot.series)) {
      g.strokeStyle = this.colors[name] || '#000';
      g.lineWidth = 1.5;
      g.beginPath();
      let pen = false;
      values.forEach((v, i) => {
        if (v === null) {
          pen = false;
          return;
        }
        const px = this.x(this.plot.t[i]);
        const py = this.y(v);
        if (pen) g.lineTo(px, py);
        else g.moveTo(px, py);
        pen = true;
      });
      g.stroke();
    }
    if (cursorT !== null && cursorT !== undefined) {
      g.strokeStyle = '#000';
      g.lineWidth = 1;
      g.beginPath();
      g.moveTo(this.x(cursorT), kMarginTop);
      g.lineTo(this.x(cursorT), c.height - kMarginBottom);
      g.stroke();
    }
  }
}
