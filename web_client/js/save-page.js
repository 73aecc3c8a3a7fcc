// "Save as a page": the toolbar's link (<a download>) to the room's saved page, GET
// /api/rooms/{room}/page.html: one HTML file that draws the room's scene with its shader
// offline, for the report. The server names the download (Content-Disposition). Its own module
// script in index.html, run once the page is parsed: it only points the link at the page's room.

import { endpoints, roomFromLocation } from './endpoints.js';

const link = document.querySelector('#btn-save-page');
if (link) link.href = endpoints(window.location, roomFromLocation(window.location)).savedPage;
