// Loads glTF files in a web engine's glTF loader inside Debian's chromium (headless, driven by
// npm puppeteer-core; all installed by scripts/bootstrap.sh) and draws each with WebGL:
//   three    three.js's GLTFLoader, which has no MSFT_lod: it draws the node the scene names;
//   babylon  Babylon.js's glTF loader, whose MSFT_lod loads every level, coarsest first, and
//            keeps the finest (progressive loading); it reports each level as it lands.
// Prints one JSON line per file: what the loader built (meshes, triangles drawn, materials,
// textures with their decoded size, MSFT_lod nodes, the LOD levels Babylon loaded; three.js also
// the skinned and morphed meshes, the scene's objects, animations and cameras) and, from the
// drawn frame, the share of pixels that are not background and the number of distinct colours.
//   NODE_PATH=BUILD/npm/node_modules node scripts/browser-load.js three|babylon FILE...
// Exit 0 when every file was tried (whatever the loader said), 2 when a tool is missing.
'use strict';
const fs = require('fs');
const http = require('http');
const path = require('path');
let puppeteer;
try {
  puppeteer = require('puppeteer-core');
} catch (e) {
  console.error('puppeteer-core is not installed (scripts/bootstrap.sh installs it from npm)');
  process.exit(2);
}
const modules = path.dirname(require.resolve('puppeteer-core/package.json')).replace(/puppeteer-core$/, '');
const client = process.argv[2];
const needs = { three: ['three/build/three.module.js'],
                babylon: ['babylonjs/babylon.js', 'babylonjs-loaders/babylonjs.loaders.min.js'] }[client];
if (!needs) {
  console.error('usage: browser-load.js three|babylon FILE...');
  process.exit(2);
}
for (const n of needs)
  if (!fs.existsSync(path.join(modules, n))) {
    console.error(`${n.split('/')[0]} is not installed (scripts/bootstrap.sh installs it from npm)`);
    process.exit(2);
  }
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromium)) {
  console.error(`${chromium} is missing (Debian package chromium)`);
  process.exit(2);
}

// What both pages report of a drawn frame (read back by the caller's function).
const countPixels = `function countPixels(px) {
  let covered = 0;
  const colours = new Set();
  for (let i = 0; i < px.length; i += 4) {
    if (px[i] || px[i + 1] || px[i + 2]) covered++;
    colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
  }
  return { covered: covered / (px.length / 4), colours: colours.size };
}`;

// three.js: an import map, the loader, a renderer, and one function per file.
const threePage = `<!doctype html><html><body>
<script type="importmap">{"imports": {"three": "/three/build/three.module.js",
  "three/addons/": "/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
${countPixels}
window.loadFile = async (url) => {
  const gltf = await new GLTFLoader().loadAsync(url);
  const out = { meshes: 0, triangles: 0, materials: new Set(), textures: [], lodNodes: 0, skinned: 0, morphed: 0,
                objects: 0 };
  gltf.scene.updateMatrixWorld(true);
  gltf.scene.traverse((o) => {
    out.objects++;
    if (o.userData && o.userData.gltfExtensions && o.userData.gltfExtensions.MSFT_lod) out.lodNodes++;
    if (!o.isMesh) return;
    out.meshes++;
    const g = o.geometry;
    if (o.isSkinnedMesh) out.skinned++;
    if (g.morphAttributes && g.morphAttributes.position && g.morphAttributes.position.length) out.morphed++;
    out.triangles += (g.index ? g.index.count : g.attributes.position.count) / 3;
    out.materials.add(o.material);
    if (o.material.map && o.material.map.image)
      out.textures.push([o.material.map.image.width, o.material.map.image.height]);
  });
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setSize(256, 256, false);
  renderer.setClearColor(0x000000, 1);
  const scene = new THREE.Scene();
  scene.add(gltf.scene);
  scene.add(new THREE.AmbientLight(0xffffff, 1.0));
  const light = new THREE.DirectionalLight(0xffffff, 2.0);
  light.position.set(1, 2, 3);
  scene.add(light);
  const box = new THREE.Box3().setFromObject(gltf.scene);
  const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
  const camera = new THREE.PerspectiveCamera(40, 1, size / 100, size * 10);
  camera.position.copy(centre).add(new THREE.Vector3(0.6, 0.5, 1).normalize().multiplyScalar(size * 1.2));
  camera.lookAt(centre);
  renderer.render(scene, camera);
  const gl = renderer.getContext();
  const px = new Uint8Array(256 * 256 * 4);
  gl.readPixels(0, 0, 256, 256, gl.RGBA, gl.UNSIGNED_BYTE, px);
  return Object.assign({ meshes: out.meshes, triangles: out.triangles, materials: out.materials.size,
                         textures: out.textures, lod_nodes: out.lodNodes, skinned: out.skinned, morphed: out.morphed,
                         objects: out.objects, animations: gltf.animations.length, cameras: gltf.cameras.length,
                         renderer: gl.getParameter(gl.VERSION) },
                       countPixels(px));
};
window.ready = true;
</script></body></html>`;

// Babylon.js: its UMD builds, an engine on a canvas, and one function per file.
const babylonPage = `<!doctype html><html><body><canvas id="c" width="256" height="256"></canvas>
<script src="/npm/babylonjs/babylon.js"></script>
<script src="/npm/babylonjs-loaders/babylonjs.loaders.min.js"></script>
<script>
${countPixels}
window.loadFile = async (url) => {
  const canvas = document.getElementById('c');
  const engine = new BABYLON.Engine(canvas, false, { preserveDrawingBuffer: true });
  const scene = new BABYLON.Scene(engine);
  scene.clearColor = new BABYLON.Color4(0, 0, 0, 1);
  const lods = [];
  let lodNodes = 0;
  const done = new Promise((resolve, reject) => {
    BABYLON.SceneLoader.OnPluginActivatedObservable.addOnce((loader) => {
      loader.onExtensionLoadedObservable.add((ext) => {
        if (ext.name === 'MSFT_lod') ext.onNodeLODsLoadedObservable.add((index) => lods.push(index));
      });
      loader.onParsedObservable.addOnce((data) => {
        for (const n of data.json.nodes || []) if (n.extensions && n.extensions.MSFT_lod) lodNodes++;
      });
      loader.onCompleteObservable.addOnce(() => resolve());
      loader.onErrorObservable.addOnce((e) => reject(new Error(String(e))));
    });
  });
  const slash = url.lastIndexOf('/') + 1;
  await BABYLON.SceneLoader.AppendAsync(url.slice(0, slash), url.slice(slash), scene);
  await done;
  await scene.whenReadyAsync();
  let meshes = 0, triangles = 0;
  const materials = new Set(), textures = [];
  for (const m of scene.meshes) {
    if (!m.isEnabled() || !m.getTotalIndices || m.getTotalIndices() === 0) continue;
    meshes++;
    triangles += m.getTotalIndices() / 3;
    if (m.material) {
      materials.add(m.material);
      const t = m.material.albedoTexture;
      if (t) textures.push([t.getSize().width, t.getSize().height]);
    }
  }
  scene.createDefaultCameraOrLight(true, true, true);
  scene.activeCamera.alpha += 0.6;
  scene.activeCamera.beta -= 0.4;
  scene.render();
  const gl = engine._gl;
  const px = new Uint8Array(256 * 256 * 4);
  gl.readPixels(0, 0, 256, 256, gl.RGBA, gl.UNSIGNED_BYTE, px);
  const result = Object.assign({ meshes, triangles, materials: materials.size, textures, lod_nodes: lodNodes,
                                 lods_loaded: lods, renderer: gl.getParameter(gl.VERSION) }, countPixels(px));
  engine.dispose();
  return result;
};
window.ready = true;
</script></body></html>`;

const files = process.argv.slice(3);
const types = { '.js': 'text/javascript', '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json',
                '.bin': 'application/octet-stream', '.png': 'image/png', '.jpg': 'image/jpeg' };
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(req.url.split('?')[0]);
  let file = null;
  if (url === '/') {
    res.writeHead(200, { 'Content-Type': 'text/html' });
    res.end(client === 'three' ? threePage : babylonPage);
    return;
  }
  if (url.startsWith('/three/')) file = path.join(modules, 'three', path.normalize(url.slice(7)));
  if (url.startsWith('/npm/')) file = path.join(modules, path.normalize(url.slice(5)));
  if (url.startsWith('/file/')) {
    // /file/K/NAME: NAME beside the K-th file given (a .gltf's buffers and images)
    const [k, ...rest] = url.slice(6).split('/');
    if (files[Number(k)]) file = path.join(path.dirname(path.resolve(files[Number(k)])), path.normalize(rest.join('/')));
  }
  if (!file || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
    res.writeHead(404);
    res.end();
    return;
  }
  res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
  res.end(fs.readFileSync(file));
});
server.listen(0, '127.0.0.1', async () => {
  const port = server.address().port;
  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--ignore-gpu-blocklist'],
  });
  try {
    const tab = await browser.newPage();
    await tab.goto(`http://127.0.0.1:${port}/`);
    await tab.waitForFunction('window.ready === true', { timeout: 30000 });
    for (let k = 0; k < files.length; ++k) {
      const url = `/file/${k}/${encodeURIComponent(path.basename(files[k]))}`;
      let line;
      try {
        line = await tab.evaluate((u) => window.loadFile(u), url);
      } catch (e) {
        line = { error: String(e.message || e).split('\n')[0] };
      }
      console.log(JSON.stringify(Object.assign({ file: files[k] }, line)));
    }
  } finally {
    await browser.close();
    server.close();
  }
});
