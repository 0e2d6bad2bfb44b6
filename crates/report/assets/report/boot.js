// The loader of report.html's 3D view (written by `coop report`, crates/report/src/modules.rs).
// three.js travels deflate-compressed and base64-encoded in the JSON block #coop-modules, a
// third of its size as text. This classic script inflates each module with the browser's
// DecompressionStream, maps its specifier to a data: URL in an import map added now (no module
// has started loading yet, so the map applies to all of them), then starts the viewer module
// (#coop-viewer), which imports 'three' as three.js documents.
(async () => {
  const status = document.getElementById('viewer-status');
  try {
    const packed = JSON.parse(document.getElementById('coop-modules').textContent);
    const imports = {};
    for (const [specifier, base64] of Object.entries(packed)) {
      const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
      const inflated = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
      const text = await new Response(inflated).text();
      imports[specifier] = `data:text/javascript,${encodeURIComponent(text)}`;
    }
    const map = document.createElement('script');
    map.type = 'importmap';
    map.textContent = JSON.stringify({ imports });
    document.head.append(map);
    const viewer = document.createElement('script');
    viewer.type = 'module';
    viewer.textContent = document.getElementById('coop-viewer').textContent;
    document.body.append(viewer);
  } catch (e) {
    status.textContent = `The 3D view cannot start in this browser: ${e.message}`;
    throw e;
  }
})();
