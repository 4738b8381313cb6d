// The parts of three.js the viewer uses, bundled by esbuild into one classic script
// (global THREE): a page opened from file:// cannot load ES modules beside it.
export {
  ArrowHelper, BoxGeometry, BufferAttribute, BufferGeometry, Color, CylinderGeometry,
  DirectionalLight, DoubleSide, Group, HemisphereLight, Line, LineBasicMaterial, LineSegments,
  Mesh, MeshLambertMaterial, PerspectiveCamera, Quaternion, REVISION, Scene, Shape, ShapeGeometry,
  SphereGeometry, Vector2, Vector3, WebGLRenderer,
} from 'three';
export { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
