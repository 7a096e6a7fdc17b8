// The page's style sheet, injected by main.js (the page has no other file).
export const css = `
html, body { margin: 0; height: 100%; font: 13px/1.4 system-ui, sans-serif; color: #222; }
#viewer { display: flex; height: 100vh; }
#view { position: relative; flex: 1 1 auto; min-width: 0; }
#view canvas { display: block; }
#labels { position: absolute; top: 0; left: 0; }
#panel { flex: 0 0 440px; overflow-y: auto; padding: 10px 14px; background: #fff; border-left: 1px solid #ddd; }
h1 { font-size: 16px; margin: 4px 0 8px; }
h2 { font-size: 13px; margin: 14px 0 4px; }
.description, .hint { color: #555; }
.note { color: #8a5a00; background: #fff6df; padding: 4px 6px; border-radius: 3px; }
.banner { color: #fff; background: #c0392b; padding: 6px 8px; border-radius: 3px; font-weight: 600; }
#pairs { border-collapse: collapse; width: 100%; margin-top: 6px; }
#pairs caption { text-align: left; font-weight: 600; padding-bottom: 4px; }
#pairs td { padding: 2px 4px; border-top: 1px solid #eee; vertical-align: top; }
#pairs td.swatch { width: 10px; }
#pairs td.distance { white-space: nowrap; font-variant-numeric: tabular-nums; }
#pairs td.bodies { color: #555; font-size: 11px; }
#pairs tr.colliding td.distance { color: #c0392b; font-weight: 700; }
.chip { display: inline-block; color: #fff; padding: 1px 6px; margin-right: 4px; border-radius: 8px; }
.pair-label { font-size: 11px; background: rgba(255, 255, 255, 0.85); border: 1px solid; border-radius: 3px; padding: 0 3px; }
.pair-label.colliding { color: #c0392b; font-weight: 700; }
#timeline { width: 100%; }
.timeline { display: flex; gap: 8px; align-items: center; }
label.joint { display: grid; grid-template-columns: 170px 1fr 80px; gap: 6px; align-items: center; font-size: 12px; }
label.joint .name { overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }
#plot { width: 100%; border: 1px solid #ddd; cursor: crosshair; }
#tooltip { position: fixed; white-space: pre; background: rgba(30, 30, 30, 0.9); color: #fff; padding: 4px 6px;
  border-radius: 3px; font-size: 11px; pointer-events: none; z-index: 10; }
#error { color: #c0392b; padding: 12px; }
`;
